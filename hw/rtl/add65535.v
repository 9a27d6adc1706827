// An add modulo 65535 in ones' complement: the 16-bit sum with its carry added back in (an
// end-around carry), which may leave 0xFFFF for 0. The Fletcher-32 units' adder
// (fletcher32_unit, fletcher32_pair), as src/backends/fpga/fletcher32.h adds.
`default_nettype none
module add65535 (
  input  wire [15:0] a,
  input  wire [15:0] b,
  output wire [15:0] sum
);
  wire [16:0] s = {1'b0, a} + {1'b0, b};
  assign sum = s[15:0] + {15'd0, s[16]};
endmodule
`default_nettype wire
