// A product the core needs once a run (the band checks' buffer sizes, the first source row's
// offset): start loads the operands; WIDTH cycles later `product` holds a x b and keeps it until
// the next start. On a part with multipliers (MULTIPLIER 1) one multiplier computes it in the
// first cycle; on a part without (an iCE40) a bit a cycle, shift and add, one adder of 2 WIDTH
// bits instead of a WIDTH x WIDTH array. Either way the core waits the same WIDTH cycles.
`default_nettype none
module run_product #(
  parameter integer WIDTH = 16,
  parameter integer MULTIPLIER = 1
) (
  input  wire                 clk,
  input  wire                 start,
  input  wire [WIDTH-1:0]     a,
  input  wire [WIDTH-1:0]     b,
  output reg  [2*WIDTH-1:0]   product
);
  generate
    if (MULTIPLIER != 0) begin : one_multiplier
      always @(posedge clk) if (start) product <= {{WIDTH{1'b0}}, a} * {{WIDTH{1'b0}}, b};
    end else begin : shift_and_add
      reg [2*WIDTH-1:0] multiplicand;
      reg [WIDTH-1:0]   multiplier;
      always @(posedge clk) begin
        if (start) begin
          product <= {2*WIDTH{1'b0}};
          multiplicand <= {{WIDTH{1'b0}}, a};
          multiplier <= b;
        end else begin
          if (multiplier[0]) product <= product + multiplicand;
          multiplicand <= multiplicand << 1;
          multiplier <= multiplier >> 1;
        end
      end
    end
  endgenerate
endmodule
`default_nettype wire
