// One SAD lane of the pass datapath: the cost of disparity index k0 + LANE for one pixel a
// cycle, as src/backends/fpga/sad_core_model.cpp sums it. The column sum |L - R| over the
// window's filtered rows is an adder tree (the rows outside the window read 0 on both sides);
// the window sum is a running sum along the row (thesis eq. 5.2): the column entering minus
// the one `window` columns back, kept in a history of the last 2^HISTORY_BITS column sums.
// Two register stages: the column sum and candidate, then the window sum as `cost`.
`default_nettype none
module sad_lane #(
  parameter integer MAX_WINDOW = 11,    // filtered rows of a line-buffer column (at most 15)
  parameter integer LANE = 0,           // this lane's offset i from the pass's first index k0
  parameter integer HISTORY_BITS = 4,   // 2^HISTORY_BITS > MAX_WINDOW
  parameter integer CB = 12             // column arithmetic, signed
) (
  input  wire                   clk,
  input  wire                   run,            // a pass runs: between passes the lane holds no cost
  input  wire [MAX_WINDOW*8-1:0] left_rows,     // L column c, the window's rows
  input  wire                   left_in,        // column c lies in the row
  input  wire [MAX_WINDOW*8-1:0] right_rows,    // R column c - dmin - k0 - LANE
  input  wire                   right_valid,    // that column lies in the row
  input  wire                   pixel,          // pixel x = c - r has a result
  input  wire signed [CB-1:0]   right_low,      // lane 0's right column against [r, W-1-r]:
  input  wire signed [CB-1:0]   right_high,     //   this lane's is LANE less
  input  wire                   searched,       // k0 + LANE < RANGE
  input  wire signed [CB-1:0]   column,         // column c one stage on (p3_c; < 0: the row's lead-in)
  input  wire [3:0]             window,
  input  wire [HISTORY_BITS-1:0] history_pointer, // where this stage's column sum goes
  output reg  [15:0]            cost            // 16'hFFFF: no candidate
);
  localparam [15:0] NONE = 16'hFFFF;
  localparam integer HISTORY = 1 << HISTORY_BITS;
  // |a - b| = (a - b) ^ s + s with s the sign: the xors go into the adder tree, the signs into
  // its adders' carry inputs, one an adder: rows 0, 2, .. 14 into level 1, rows 1, 5, 9, 13 into
  // level 2, rows 3 and 11 into level 3, row 7 into the last (row 15 is never used: windows
  // are odd, at most 15). One carry chain a row, and no count of the signs after the tree: that
  // count was the lane's critical path on the iCE40 (hw/pnr.sh).
  wire [7:0]  diff [0:15];
  /* verilator lint_off UNUSEDSIGNAL */
  wire [15:0] negative;               // bit 15: row 15, never used
  /* verilator lint_on UNUSEDSIGNAL */
  genvar t;
  generate
    for (t = 0; t < 16; t = t + 1) begin : rows
      if (t < MAX_WINDOW) begin : used
        wire [8:0] d = {1'b0, left_rows[t * 8 +: 8]} - {1'b0, right_rows[t * 8 +: 8]};
        assign diff[t] = d[7:0] ^ {8{d[8]}};
        assign negative[t] = d[8];
      end else begin : unused
        assign diff[t] = 8'd0;
        assign negative[t] = 1'b0;
      end
    end
  endgenerate
  wire [8:0]  sum2 [0:7];
  wire [9:0]  sum4 [0:3];
  wire [10:0] sum8 [0:1];
  generate
    for (t = 0; t < 8; t = t + 1) begin : level1
      assign sum2[t] = {1'b0, diff[2 * t]} + {1'b0, diff[2 * t + 1]} + {8'd0, negative[2 * t]};
    end
    for (t = 0; t < 4; t = t + 1) begin : level2
      assign sum4[t] = {1'b0, sum2[2 * t]} + {1'b0, sum2[2 * t + 1]} + {9'd0, negative[4 * t + 1]};
    end
    for (t = 0; t < 2; t = t + 1) begin : level3
      assign sum8[t] = {1'b0, sum4[2 * t]} + {1'b0, sum4[2 * t + 1]} + {10'd0, negative[8 * t + 3]};
    end
  endgenerate
  wire [11:0] column_sum = (left_in && right_valid) ? {1'b0, sum8[0]} + {1'b0, sum8[1]} + {11'd0, negative[7]} : 12'd0;
  // the right column x - dmin - k0 - LANE must lie in [r, W-1-r]: against the lane's offset
  /* verilator lint_off WIDTH */
  localparam signed [CB-1:0] OFFSET = LANE;
  /* verilator lint_on WIDTH */
  wire candidate = pixel && right_low >= OFFSET && right_high + OFFSET >= 0 && searched;
  wire signed [CB-1:0] window_s = {{(CB-4){1'b0}}, window};
  reg  [11:0] held_column;
  reg         held_candidate;
  reg  [15:0] window_sum;
  // the last HISTORY column sums: the one leaving is `window` columns back
  reg  [11:0] history [0:HISTORY-1];
  wire [HISTORY_BITS-1:0] leaving_at = history_pointer - window[HISTORY_BITS-1:0];
  wire [11:0] leaving = column >= window_s ? history[leaving_at] : 12'd0;
  wire [15:0] next_sum = window_sum + {4'd0, held_column} - {4'd0, leaving};
  always @(posedge clk) begin
    if (!run) begin
      cost <= NONE;
      held_candidate <= 1'b0;
    end else begin
      held_column <= column_sum;
      held_candidate <= candidate;
      history[history_pointer] <= held_column;
      window_sum <= column < 0 ? 16'd0 : next_sum;
      cost <= held_candidate && column >= 0 ? next_sum : NONE;
    end
  end
endmodule
`default_nettype wire
