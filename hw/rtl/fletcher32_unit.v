// Fletcher-32 of the result words in address order, one or two words a cycle (the writer's
// port): sum1 += w, sum2 += sum1 modulo 65535, as src/backends/fpga/fletcher32.h. The sums are
// kept in ones' complement (add65535: an add with end-around carry is an add modulo 65535 that
// may leave 0xFFFF for 0); `value` shows them as the model does, 0 .. 65534.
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
  wire [15:0] a, b, s2a, s2b;
  add65535 first_word (.a(sum1), .b(word0), .sum(a));
  add65535 second_word (.a(a), .b(word1), .sum(b));
  add65535 first_sum2 (.a(sum2), .b(a), .sum(s2a));
  add65535 second_sum2 (.a(s2a), .b(b), .sum(s2b));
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
