// Fletcher-32 of the result words in address order, one or two words a cycle (the writer's
// port): sum1 += w, sum2 += sum1 modulo 65535, as src/backends/fpga/fletcher32.h. The sums are
// kept in ones' complement (an add with end-around carry is an add modulo 65535 that may leave
// 0xFFFF for 0); `value` shows them as the model does, 0 .. 65534.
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
  function [15:0] add65535(input [15:0] a, input [15:0] b);
    reg [16:0] s;
    begin
      s = {1'b0, a} + {1'b0, b};
      add65535 = s[15:0] + {15'd0, s[16]};
    end
  endfunction
  wire [15:0] a = add65535(sum1, word0);
  wire [15:0] b = add65535(a, word1);
  wire [15:0] s2a = add65535(sum2, a);
  wire [15:0] s2b = add65535(s2a, b);
  always @(posedge clk) begin
    if (clear) begin
      sum1 <= 16'd0;
      sum2 <= 16'd0;
    end else if (add) begin
      sum1 <= two ? b : a;
      sum2 <= two ? s2b : s2a;
    end
  end
  assign value = {sum2 == 16'hFFFF ? 16'd0 : sum2, sum1 == 16'hFFFF ? 16'd0 : sum1};
endmodule
`default_nettype wire
