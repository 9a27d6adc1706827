// Two Fletcher-32 sums over two interleaved streams of words, a word a cycle into the stream
// `second` selects: the sweeps' INPUT_CHECKSUM_LEFT and _RIGHT (the answers alternate left word,
// right word). One pair of adders serves both sums, as the words never come together; the
// sums as fletcher32_unit keeps them (ones' complement), `first_value`/`second_value` as the
// model shows them, 0 .. 65534 each half.
`default_nettype none
module fletcher32_pair (
  input  wire        clk,
  input  wire        clear,
  input  wire        add,        // take word into the stream `second` selects
  input  wire        second,
  input  wire [15:0] word,
  output wire [31:0] first_value,
  output wire [31:0] second_value
);
  reg [15:0] sum1 [0:1];
  reg [15:0] sum2 [0:1];
  wire [15:0] next1, next2;
  add65535 word_in (.a(sum1[second]), .b(word), .sum(next1));
  add65535 sum1_in (.a(sum2[second]), .b(next1), .sum(next2));
  always @(posedge clk) begin
    if (clear) begin
      sum1[0] <= 16'd0; sum1[1] <= 16'd0;
      sum2[0] <= 16'd0; sum2[1] <= 16'd0;
    end else if (add) begin
      sum1[second] <= next1;
      sum2[second] <= next2;
    end
  end
  function [31:0] shown(input [15:0] s2, input [15:0] s1);
    shown = {s2 == 16'hFFFF ? 16'd0 : s2, s1 == 16'hFFFF ? 16'd0 : s1};
  endfunction
  assign first_value = shown(sum2[0], sum1[0]);
  assign second_value = shown(sum2[1], sum1[1]);
endmodule
`default_nettype wire
