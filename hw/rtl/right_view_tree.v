// The right view's tree: lane i's cost LANES - 1 - i cycles late, so that all lanes hold right
// column xr = x - (LANES - 1) - dmin - k0 together; a pipelined tree of log2(LANES) levels, a
// register after each, keeps the smallest cost, on ties the lower lane. `root` is {cost, lane}
// of right column `column`; `column_read` is the column one cycle earlier (its stored state
// is read then). LANES is a power of two, at least 4.
`default_nettype none
module right_view_tree #(
  parameter integer LANES = 4,
  parameter integer CB = 12               // column arithmetic, signed
) (
  input  wire                clk,
  input  wire [16*LANES-1:0] costs,       // lane i: cost of pixel x, index k0 + i
  input  wire signed [CB-1:0] x,
  input  wire signed [CB-1:0] dmin,
  input  wire [6:0]          lane_base,   // k0
  output wire [23:0]         root,
  output wire signed [CB-1:0] column,
  output wire signed [CB-1:0] column_read
);
  localparam integer LEVELS = $clog2(LANES);
  /* verilator lint_off WIDTH */
  localparam signed [CB-1:0] SKEW_S = LANES - 1;
  /* verilator lint_on WIDTH */
  wire [24*LANES-1:0] leaf;                // lane i: {cost, i}
  genvar g;
  generate
    for (g = 0; g < LANES; g = g + 1) begin : right_delay
      localparam [7:0] LANE = g;
      localparam integer LATE = LANES - 1 - g;
      if (LATE == 0) begin : now
        assign leaf[24 * g +: 24] = {costs[g * 16 +: 16], LANE};
      end else begin : late
        reg [16*LATE-1:0] delayed;
        if (LATE == 1) begin : one
          always @(posedge clk) delayed <= costs[g * 16 +: 16];
        end else begin : several
          always @(posedge clk) delayed <= {delayed[16*(LATE-1)-1:0], costs[g * 16 +: 16]};
        end
        assign leaf[24 * g +: 24] = {delayed[16*LATE-1 -: 16], LANE};
      end
    end
  endgenerate
  function [23:0] smaller(input [23:0] a, input [23:0] b);
    smaller = b[23:8] < a[23:8] ? b : a;
  endfunction
  // node j of level l keeps the smaller of nodes 2j and 2j+1 of level l-1 (level 0: the leaves)
  reg  [24*LANES-1:0] tree [1:LEVELS];
  reg  signed [CB-1:0] right_x [0:LEVELS-1];
  integer i, l;
  always @(posedge clk) begin
    for (i = 0; i < LANES / 2; i = i + 1) tree[1][24 * i +: 24] <= smaller(leaf[48 * i +: 24], leaf[48 * i + 24 +: 24]);
    for (l = 2; l <= LEVELS; l = l + 1)
      for (i = 0; i < (LANES >> l); i = i + 1) tree[l][24 * i +: 24] <= smaller(tree[l - 1][48 * i +: 24], tree[l - 1][48 * i + 24 +: 24]);
    right_x[0] <= x - SKEW_S - dmin - $signed({5'd0, lane_base});
    for (l = 1; l < LEVELS; l = l + 1) right_x[l] <= right_x[l - 1];
  end
  assign root = tree[LEVELS][23:0];
  assign column = right_x[LEVELS - 1];
  assign column_read = right_x[LEVELS - 2];
endmodule
`default_nettype wire
