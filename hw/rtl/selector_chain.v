// The selector chain: a selector_stage a lane, stage i taking lane i's cost i cycles after
// lane 0's (a shift register of i costs), as a pixel's state passes a stage a cycle. The
// state comes in as the pixel's stored state (or the initial one on a row's first pass) and
// goes out LANES cycles later, the pass's LANES disparities fed in index order.
`default_nettype none
module selector_chain #(
  parameter integer LANES = 4
) (
  input  wire               clk,
  input  wire [16*LANES-1:0] costs,       // lane i: cost of pixel x_in, index k0 + i
  input  wire [LANES-1:0]   searched,     // lane i's index k0 + i < RANGE
  input  wire [6:0]         lane_base,    // k0
  input  wire [95:0]        state_in,
  input  wire [10:0]        x_in,
  input  wire               valid_in,
  output wire [95:0]        state_out,
  output wire [10:0]        x_out,
  output wire               valid_out
);
  wire [96*(LANES+1)-1:0] chain_state;
  wire [11*(LANES+1)-1:0] chain_x;
  wire [LANES:0]          chain_valid;
  assign chain_state[95:0] = state_in;
  assign chain_x[10:0] = x_in;
  assign chain_valid[0] = valid_in;
  genvar g;
  generate
    for (g = 0; g < LANES; g = g + 1) begin : chain
      localparam [7:0] LANE = g;
      wire [15:0] cost_now;
      if (g == 0) begin : now
        assign cost_now = costs[15:0];
      end else begin : later
        reg [16*g-1:0] delayed;   // a shift register of g costs
        if (g == 1) begin : one
          always @(posedge clk) delayed <= costs[g * 16 +: 16];
        end else begin : several
          always @(posedge clk) delayed <= {delayed[16*(g-1)-1:0], costs[g * 16 +: 16]};
        end
        assign cost_now = delayed[16*g-1 -: 16];
      end
      selector_stage stage (
        .clk(clk), .feed(searched[g]), .index1({1'b0, lane_base} + LANE + 8'd1),
        .cost(cost_now), .state_in(chain_state[96 * g +: 96]), .x_in(chain_x[11 * g +: 11]),
        .valid_in(chain_valid[g]), .state_out(chain_state[96 * (g + 1) +: 96]),
        .x_out(chain_x[11 * (g + 1) +: 11]), .valid_out(chain_valid[g + 1]));
    end
  endgenerate
  assign state_out = chain_state[96 * LANES +: 96];
  assign x_out = chain_x[11 * LANES +: 11];
  assign valid_out = chain_valid[LANES];
endmodule
`default_nettype wire
