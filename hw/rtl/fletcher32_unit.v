// Fletcher-32 of the result words in address order, one or two words a cycle (the writer's
// port): sum1 += w, sum2 += sum1 modulo 65535, as src/backends/fpga/fletcher32.h.
`default_nettype none
module fletcher32_unit (
  input  wire        clk,
  input  wire        clear,
  input  wire        add,       // take word0 (and word1 when two)
  input  wire        two,
  input  wire [15:0] word0,
  input  wire [15:0] word1,
  output wire [31:0] value
);
  reg [15:0] sum1, sum2;
  // x modulo 65535 for x < 4 * 65536: 65536 = 1 (mod 65535).
  function [15:0] mod65535(input [17:0] x);
    reg [16:0] folded;
    begin
      folded = {1'b0, x[15:0]} + {15'd0, x[17:16]};
      mod65535 = folded >= 17'd65535 ? folded[15:0] - 16'd65535 : folded[15:0];
    end
  endfunction
  wire [15:0] a = mod65535({2'b00, sum1} + {2'b00, word0});
  wire [15:0] b = mod65535({2'b00, a} + {2'b00, word1});
  wire [15:0] s2a = mod65535({2'b00, sum2} + {2'b00, a});
  wire [15:0] s2b = mod65535({2'b00, s2a} + {2'b00, b});
  always @(posedge clk) begin
    if (clear) begin
      sum1 <= 16'd0;
      sum2 <= 16'd0;
    end else if (add) begin
      sum1 <= two ? b : a;
      sum2 <= two ? s2b : s2a;
    end
  end
  assign value = {sum2, sum1};
endmodule
`default_nettype wire
