// A timing harness for place and route (hw/pnr.sh): the core's pass and compact datapath, the
// modules stereo_sad_core instantiates, between registers, with no I/O but a clock, a seed
// and one output pin: LANES sad_lanes (their right rows through a shift register from lane to
// lane, as the core's) into the selector_chain and the right_view_tree, and compact_checks
// (MULTIPLIER 0: a part without multipliers). Every input is a bit of a SOURCE-bit shift
// register fed by a 32-bit LFSR (so nothing is constant and nothing is optimized away); every
// output goes into a register, and the registers are folded into one. The paths a place and
// route times are then the datapath's own, register to register, as in the core: a lane's two
// stages, a selector stage a cycle, a tree level a cycle, a compact stage a cycle. (In the core
// the selector chain's and the compact stage's inputs come from block RAM outputs, here from
// flip-flops.)
`default_nettype none
module datapath_timing #(
  parameter integer LANES = 4,
  parameter integer MAX_WINDOW = 11,
  parameter integer CB = 12
) (
  input  wire clk,
  input  wire seed,
  output reg  folded
);
  localparam integer FW = MAX_WINDOW * 8;
  localparam integer HISTORY_BITS = MAX_WINDOW < 8 ? 3 : 4;
  // the inputs, in one shift register
  localparam integer LANE_IN = FW + 1 + LANES;                  // the right column, the lanes' searched
  localparam integer SHARED_IN = FW + 1 + 1 + 3 * CB + 4 + HISTORY_BITS + 1 + 7 + 96 + 11 + 1 + CB;
  localparam integer CHECK_IN = 3 + 80 + 1 + CB + 8 + 5 * 16;
  localparam integer N = LANE_IN + SHARED_IN + CHECK_IN;
  localparam integer SOURCE = 256;
  reg [31:0]  lfsr;
  reg [SOURCE-1:0] source;
  always @(posedge clk) begin
    lfsr <= {lfsr[30:0], seed ^ lfsr[31] ^ lfsr[21] ^ lfsr[1] ^ lfsr[0]};
    source <= {source[SOURCE-2:0], lfsr[31]};
  end
  // input bit i is source bit 7 i modulo SOURCE: a few inputs a flip-flop, none constant
  wire [N-1:0] in;
  genvar g;
  generate
    for (g = 0; g < N; g = g + 1) begin : inputs
      assign in[g] = source[(7 * g) % SOURCE];
    end
  endgenerate
  // shared inputs
  wire [FW-1:0]        left_rows = in[0 +: FW];
  wire                 left_in = in[FW];
  wire                 pixel = in[FW + 1];
  wire signed [CB-1:0] right_low = in[FW + 2 +: CB];
  wire signed [CB-1:0] right_high = in[FW + 2 + CB +: CB];
  wire signed [CB-1:0] column = in[FW + 2 + 2 * CB +: CB];
  wire [3:0]           window = in[FW + 2 + 3 * CB +: 4];
  wire [HISTORY_BITS-1:0] history_pointer = in[FW + 6 + 3 * CB +: HISTORY_BITS];
  localparam integer S0 = FW + 6 + 3 * CB + HISTORY_BITS;
  wire                 run = in[S0];
  wire [6:0]           lane_base = in[S0 + 1 +: 7];
  wire [95:0]          state_in = in[S0 + 8 +: 96];
  wire [10:0]          x_in = in[S0 + 104 +: 11];
  wire                 valid_in = in[S0 + 115];
  wire signed [CB-1:0] dmin = in[S0 + 116 +: CB];
  localparam integer L0 = SHARED_IN;
  localparam integer C0 = SHARED_IN + LANE_IN;

  wire [16*LANES-1:0] costs;
  wire [LANES-1:0]    searched;
  reg  [(FW+1)*LANES-1:0] shift_right;   // lane i: {valid, R column c - dmin - k0 - i}
  always @(posedge clk) shift_right <= {shift_right[(FW+1)*(LANES-1)-1:0], in[L0 +: FW + 1]};
  generate
    for (g = 0; g < LANES; g = g + 1) begin : lanes
      assign searched[g] = in[L0 + FW + 1 + g];
      sad_lane #(.MAX_WINDOW(MAX_WINDOW), .LANE(g), .HISTORY_BITS(HISTORY_BITS), .CB(CB)) lane (
        .clk(clk), .run(run), .left_rows(left_rows), .left_in(left_in),
        .right_rows(shift_right[g * (FW + 1) +: FW]), .right_valid(shift_right[g * (FW + 1) + FW]),
        .pixel(pixel), .right_low(right_low), .right_high(right_high), .searched(searched[g]),
        .column(column), .window(window), .history_pointer(history_pointer),
        .cost(costs[g * 16 +: 16]));
    end
  endgenerate
  wire [95:0] state_out;
  wire [10:0] x_out;
  wire        valid_out;
  selector_chain #(.LANES(LANES)) selectors (
    .clk(clk), .costs(costs), .searched(searched), .lane_base(lane_base), .state_in(state_in),
    .x_in(x_in), .valid_in(valid_in), .state_out(state_out), .x_out(x_out), .valid_out(valid_out));
  wire [23:0] root;
  wire signed [CB-1:0] rx, rx_read;
  right_view_tree #(.LANES(LANES), .CB(CB)) right_view (
    .clk(clk), .costs(costs), .x(column), .dmin(dmin), .lane_base(lane_base), .root(root),
    .column(rx), .column_read(rx_read));
  wire        checked_valid, checks_busy;
  wire [15:0] word;
  compact_checks #(.CB(CB), .MAX_WINDOW(MAX_WINDOW), .MULTIPLIER(0)) pixel_checks (
    .clk(clk), .clear(in[C0]), .enable(in[C0 + 1]), .valid(in[C0 + 2]), .state(in[C0 + 3 +: 80]),
    .has_best(in[C0 + 83]), .d(in[C0 + 84 +: CB]), .view1(in[C0 + 84 + CB +: 8]),
    .checks(in[C0 + 92 + CB +: 16]), .lr_max_diff(in[C0 + 108 + CB +: 16]),
    .uniqueness_ratio(in[C0 + 124 + CB +: 16]), .cost_low(in[C0 + 140 + CB +: 16]),
    .cost_high(in[C0 + 156 + CB +: 16]), .valid_out(checked_valid), .word(word), .busy(checks_busy));
  localparam integer OUTS = 96 + 11 + 1 + 24 + 2 * CB + 2 + 16;
  reg [OUTS-1:0] outs;
  always @(posedge clk) begin
    outs <= {state_out, x_out, valid_out, root, rx, rx_read, checked_valid, checks_busy, word};
    folded <= ^outs;
  end
endmodule
`default_nettype wire
