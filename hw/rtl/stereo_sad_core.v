// stereo_sad_core: the SAD block-matching core of embedded_stereo's FPGA device (issue 10),
// bit for bit what src/backends/fpga/sad_core_model.cpp computes and the register map of
// hw/registers.yaml (through the generated fpga_interface.vh). docs/fpga_core.md describes it.
//
// Ports: the device's 16-bit CPU bus (word offsets of its 64 KB region), the interrupt, and
// the SRAM controller's ports (reads: a word a cycle, in order; writes: one or two adjacent
// words a cycle). A run of one band goes through these phases, one after the other:
//   check   -> the registers latched at START, checked as the device model does (19 cycles: the
//              checks' products take 16, a bit a cycle on a part without multipliers,
//              MULTIPLIERS 0, and the same wait on one with them);
//   sweep   -> one input row of both images read from SRAM (two pixels a word, each image's words
//              into a Fletcher-32 sum of its own, fletcher32_pair: INPUT_CHECKSUM_*) and shifted into
//              the line buffers, a column a cycle: the x-Sobel (or the pixels as they are) of the
//              row before it joins the `window` filtered rows, the two raw rows move along;
//              window + 2 sweeps fill the buffers, one more precedes every further result row;
//   pass    -> per result row, ceil(RANGE / LANES) sweeps of the line buffers: LANES SAD lanes
//              (sad_lane) cost LANES disparities of a column a cycle (column sums over the window
//              rows, then the window sum as a running sum along the row, thesis eq. 5.2), the
//              selector chain (selector_chain) takes each pixel's costs in disparity order (a
//              stage a lane), the right-view tree (right_view_tree) takes the costs of one right
//              column a cycle; their states wait in block RAM between passes;
//   write   -> the row's RESULT_WORDS planes from those block RAMs to SRAM in address order, two
//              words a cycle as fast as the SRAM takes them, through the Fletcher-32 unit; word 1
//              carries the minimum-SAD flags (the best cost against COST_LOW and COST_HIGH); in the
//              compact mode a word a pixel through compact_checks.
`default_nettype none
module stereo_sad_core (
  input  wire        clk,
  input  wire        reset,        // power-up reset (synchronous)
  // CPU bus: word offsets of the device region; a read answers in bus_read_data next cycle
  input  wire [14:0] bus_address,
  input  wire        bus_write,
  input  wire        bus_read,
  input  wire [15:0] bus_write_data,
  output reg  [15:0] bus_read_data,
  output wire        irq,
  output wire        busy,         // a run is in progress (STATUS.BUSY)
  // SRAM controller, reads: a request is taken when read_ready; the words come back in order
  output wire        read_request,
  output wire [18:0] read_address,
  input  wire        read_ready,
  input  wire        read_valid,
  input  wire [15:0] read_data,
  // SRAM controller, writes: write_data[15:0] to write_address (and [31:16] to the next word
  // when write_two), taken when write_ready; write_idle: every taken word is in the SRAM
  output wire        write_request,
  output wire [18:0] write_address,
  output wire [31:0] write_data,
  output wire        write_two,
  input  wire        write_ready,
  input  wire        write_idle
);
/* verilator lint_off UNUSEDPARAM */
`include "fpga_interface.vh"
/* verilator lint_on UNUSEDPARAM */
  parameter integer MAX_WIDTH = ES_MAX_WIDTH;
  parameter integer MAX_WINDOW = ES_MAX_WINDOW;
  parameter integer LANES = ES_PARALLEL_DISPARITIES;
  parameter integer MULTIPLIERS = 1;               // the part has multipliers (0: an iCE40)
  localparam integer MAX_RANGE = ES_MAX_RANGE;
  localparam [15:0] NONE = ES_NO_COST;
  localparam integer SLOTS = MAX_WINDOW + 2;       // filtered rows, then the two raw rows
  localparam integer VW = SLOTS * 8;               // a line-buffer column
  localparam integer FW = MAX_WINDOW * 8;          // its filtered rows
  localparam integer HALF = (MAX_WIDTH + 1) / 2;   // words of a row, pixel pairs
  localparam integer CB = 12;                      // column arithmetic, signed
  localparam integer SKEW = LANES - 1;             // lanes behind the first in the shift register
  localparam [95:0] INITIAL_STATE = {NONE, NONE, NONE, NONE, NONE, 16'd0};

  // ---------------------------------------------------------------- registers
  reg [15:0] r_frame_id, r_result_frame_id, r_width, r_height, r_stride, r_window, r_min_disparity;
  reg [15:0] r_range, r_prefilter, r_prefilter_cap, r_first_row, r_rows, r_result_words, r_scratch;
  reg [15:0] r_left_lo, r_left_hi, r_right_lo, r_right_hi, r_result_lo, r_result_hi;
  reg [15:0] r_cost_low, r_cost_high, r_checks, r_lr_max_diff, r_uniqueness_ratio;
  reg [15:0] r_runs_done, r_runs_failed, r_resets;
  reg [31:0] r_checksum, r_cycles, r_input_left, r_input_right;
  reg        irq_enable, st_busy, st_done, st_error, st_irq;
  reg [7:0]  st_code;
  assign irq = st_irq;
  assign busy = st_busy;

  // The run's copy of the registers, latched at START.
  reg [15:0] w_width, w_height, w_stride, w_window, w_min_disparity, w_range, w_prefilter, w_cap;
  reg [15:0] w_first_row, w_rows, w_result_words, w_frame_id, w_cost_low, w_cost_high;
  reg [15:0] w_checks, w_lr_max_diff, w_uniqueness_ratio;
  reg [31:0] w_left, w_right, w_result;
  wire [7:0] check_code;
  wire       check_start;          // the first cycle of the checks: the latched registers valid
  band_check #(.MAX_WIDTH(MAX_WIDTH), .MAX_WINDOW(MAX_WINDOW), .MAX_RANGE(MAX_RANGE),
               .SRAM_WORDS(ES_SRAM_WORDS), .MULTIPLIER(MULTIPLIERS)) band_checker (
    .clk(clk), .start(check_start), .width(w_width), .height(w_height), .stride(w_stride),
    .window(w_window), .min_disparity(w_min_disparity), .range(w_range), .prefilter(w_prefilter),
    .prefilter_cap(w_cap), .output_first_row(w_first_row), .output_rows(w_rows),
    .result_words(w_result_words), .checks(w_checks), .lr_max_diff(w_lr_max_diff),
    .uniqueness_ratio(w_uniqueness_ratio), .left_base(w_left), .right_base(w_right),
    .result_base(w_result), .code(check_code));

  // Geometry of the run in the widths the datapath uses (valid once checked).
  wire [10:0] width = w_width[10:0];
  wire [3:0]  window = w_window[3:0];
  wire [2:0]  radius = w_window[3:1];
  wire signed [CB-1:0] dmin = {{(CB-9){w_min_disparity[8]}}, w_min_disparity[8:0]};
  wire [7:0]  range = w_range[7:0];
  wire [5:0]  cap = w_cap[5:0];
  wire        xsobel = w_prefilter[0];
  wire [2:0]  result_words = w_result_words[2:0];
  wire signed [CB-1:0] width_s = {1'b0, width};
  wire signed [CB-1:0] radius_s = {{(CB-3){1'b0}}, radius};
  localparam integer LANE_BITS = $clog2(LANES);    // LANES is a power of two
  /* verilator lint_off UNUSEDSIGNAL */
  function [6:0] lane_base_of(input [5:0] pass);
    reg [11:0] wide;
    begin
      wide = {6'd0, pass} << LANE_BITS;
      lane_base_of = wide[6:0];
    end
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */
  /* verilator lint_off WIDTH */
  localparam [8:0] LANES9 = LANES;
  localparam [15:0] MAX_WIDTH16 = MAX_WIDTH, MAX_RANGE16 = MAX_RANGE, LANES16 = LANES;
  localparam signed [CB-1:0] SKEW_S = SKEW;
  /* verilator lint_on WIDTH */
  /* verilator lint_off UNUSEDSIGNAL */
  wire [8:0]  range_up = {1'b0, range} + LANES9 - 9'd1;
  wire [8:0]  passes_wide = range_up >> LANE_BITS;
  wire [5:0]  passes = passes_wide[5:0];          // at most 128 / 4
  /* verilator lint_on UNUSEDSIGNAL */
  wire [9:0]  pairs = width[10:1] + {9'd0, width[0]};

  // ---------------------------------------------------------------- control
  localparam [2:0] S_IDLE = 3'd0, S_CHECK = 3'd1, S_SWEEP = 3'd2, S_PASS = 3'd3, S_WRITE = 3'd4,
                   S_FLUSH = 3'd5;
  reg [2:0]  phase;
  reg [4:0]  check_wait;       // cycles into the checks
  // band_check's code and the first source offset (run_product) are ready 18 cycles after
  // check_start: the operands' load, 16 product cycles, the code's register
  localparam [4:0] CHECKED = 5'd18;
  reg [15:0] sweep_index;      // sweeps done this run
  reg [15:0] row_index;        // result row
  reg [5:0]  pass_index;
  reg        phase_start;      // first cycle of a sweep, pass or write phase
  wire       sweep_done, pass_done, write_done;
  wire [15:0] fill_sweeps = {12'd0, window} + 16'd2;

  wire control_write = bus_write && bus_address == ES_REG_CONTROL;
  wire do_reset = control_write && bus_write_data[ES_CONTROL_RESET_BIT];
  wire do_start = control_write && bus_write_data[ES_CONTROL_START_BIT] && (!st_busy || do_reset);

  // ---------------------------------------------------------------- SRAM reads (sweeps)
  // Requests alternate left word q, right word q of the sweep's source row; the answers come
  // back in that order into two 8-word FIFOs. pending: requests whose answer has not come;
  // discard: answers still owed to an aborted run.
  reg [18:0] left_row_base, right_row_base;
  reg [9:0]  request_word;
  reg        request_right;
  reg [3:0]  pairs_ahead;      // requested pairs not yet taken by the sweep
  reg [4:0]  pending, discard;
  reg        answer_right;
  reg [15:0] fifo_left [0:7];
  reg [15:0] fifo_right [0:7];
  reg [2:0]  left_head, left_tail, right_head, right_tail;
  reg [3:0]  left_count, right_count;
  wire requesting = phase == S_SWEEP && !phase_start && request_word < pairs &&
                    (request_right || pairs_ahead < 4'd7);
  assign read_request = requesting;
  assign read_address = (request_right ? right_row_base : left_row_base) + {9'd0, request_word};
  wire request_taken = requesting && read_ready;
  wire answer = read_valid && discard == 5'd0;
  // The checksums of what the sweeps read (INPUT_CHECKSUM_LEFT, _RIGHT): each answer into its
  // image's Fletcher-32 sum as it arrives, in the order read.
  wire [31:0] input_left_value, input_right_value;
  fletcher32_pair input_sums (
    .clk(clk), .clear(phase == S_CHECK), .add(answer), .second(answer_right), .word(read_data),
    .first_value(input_left_value), .second_value(input_right_value));

  // ---------------------------------------------------------------- line buffers
  // Column c of each image's line buffer: filtered rows, newest first (slot 0 = the window's
  // bottom row), then raw rows n-1 and n of the last sweep.
  reg         lb_read;
  reg  [9:0]  lb_left_read_address, lb_right_read_address;
  wire [VW-1:0] lb_left_q, lb_right_q;
  reg         lb_write;
  reg  [9:0]  lb_write_address;
  reg  [VW-1:0] lb_left_new, lb_right_new;
  sdp_ram #(.WIDTH(VW), .DEPTH(MAX_WIDTH), .ADDR_BITS(10)) left_lines (
    .clk(clk), .write_enable(lb_write), .write_address(lb_write_address), .write_data(lb_left_new),
    .read_enable(lb_read), .read_address(lb_left_read_address), .read_data(lb_left_q));
  sdp_ram #(.WIDTH(VW), .DEPTH(MAX_WIDTH), .ADDR_BITS(10)) right_lines (
    .clk(clk), .write_enable(lb_write), .write_address(lb_write_address), .write_data(lb_right_new),
    .read_enable(lb_read), .read_address(lb_right_read_address), .read_data(lb_right_q));

  // ---------------------------------------------------------------- sweep datapath
  // Ingest u = 0 .. width (width: a column past the edge, so the last column's filter has
  // its neighbour); then the column u-1 is filtered and written while u+1 is read.
  reg  [10:0] ingest;
  reg  [15:0] hold_left, hold_right;
  reg         s1_valid;
  reg  [10:0] s1_column;
  reg  [7:0]  s1_left, s1_right;
  reg  [VW+7:0] win_left [0:2];
  reg  [VW+7:0] win_right [0:2];
  reg  [1:0]  win_valid;
  reg  [10:0] win_column [0:1];
  wire ingest_even = !ingest[0] && ingest < width;
  wire sweep_advance = phase == S_SWEEP && !phase_start &&
                       (!ingest_even || (left_count != 4'd0 && right_count != 4'd0));
  wire [15:0] left_word = ingest[0] ? hold_left : fifo_left[left_head];
  wire [15:0] right_word = ingest[0] ? hold_right : fifo_right[right_head];
  wire pop = sweep_advance && ingest_even;

  // The filtered column and the shifted line-buffer column of one image.
  /* verilator lint_off UNUSEDSIGNAL */
  function [VW-1:0] shifted_column(input [VW+7:0] left, input [VW+7:0] centre, input [VW+7:0] right,
                                   input sobel, input [5:0] clamp_cap);
    reg signed [11:0] g;
    reg signed [11:0] capped;
    reg [7:0] filtered;
    reg [7:0] above_l, above_r, row_l, row_r, below_l, below_r;
    begin
      above_l = left[FW +: 8];       above_r = right[FW +: 8];
      row_l = left[FW + 8 +: 8];     row_r = right[FW + 8 +: 8];
      below_l = left[VW +: 8];       below_r = right[VW +: 8];
      g = ($signed({4'd0, above_r}) - $signed({4'd0, above_l})) +
          (($signed({4'd0, row_r}) - $signed({4'd0, row_l})) <<< 1) +
          ($signed({4'd0, below_r}) - $signed({4'd0, below_l}));
      capped = g > $signed({6'd0, clamp_cap}) ? $signed({6'd0, clamp_cap})
             : g < -$signed({6'd0, clamp_cap}) ? -$signed({6'd0, clamp_cap}) : g;
      filtered = sobel ? capped[7:0] + {2'd0, clamp_cap} : centre[FW + 8 +: 8];
      shifted_column = {centre[VW +: 8], centre[FW + 8 +: 8], centre[FW - 9:0], filtered};
    end
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */
  wire [10:0] c_write = win_column[1];
  reg at_left_edge, at_right_edge;          // c_write is the row's first or last column
  wire [10:0] last_column = width - 11'd1;
  wire write_column = sweep_advance && win_valid[1] && c_write < width;
  assign sweep_done = write_column && at_right_edge;

  // ---------------------------------------------------------------- pass datapath
  reg  [6:0]  lane_base;                    // k0 = 16 x pass
  reg  [11:0] pass_step;                    // t: the column read is t - SKEW
  wire        pass_run = phase == S_PASS && !phase_start;
  wire signed [CB-1:0] c0 = $signed({1'b0, pass_step[10:0]}) - SKEW_S;
  wire signed [CB-1:0] cr0 = c0 - dmin - $signed({5'd0, lane_base});
  wire left_in = c0 >= 0 && c0 < width_s;
  wire right_in = cr0 >= 0 && cr0 < width_s;
  // Filtered rows of the window only: the others read as 0 on both sides (|0 - 0| = 0).
  wire [FW-1:0] window_mask;
  genvar g;
  generate
    for (g = 0; g < MAX_WINDOW; g = g + 1) begin : mask_rows
      localparam [3:0] ROW = g;
      assign window_mask[g * 8 +: 8] = ROW < window ? 8'hFF : 8'h00;
    end
  endgenerate
  reg                  p1_left_in, p1_right_in;
  reg  signed [CB-1:0] p1_c;
  reg  [FW-1:0]        p2_left;                // L column c
  reg                  p2_left_in;
  reg  signed [CB-1:0] p2_c;
  reg  [(FW+1)*LANES-1:0] shift_right;         // lane i: {valid, R column c - dmin - k0 - i}
  reg  signed [CB-1:0] p3_c, p3_x;
  reg                  p3_pixel;
  reg  [10:0]          p4_x;
  reg                  p4_pixel;
  reg  signed [CB-1:0] p4_xs;
  wire [16*LANES-1:0]  p4_cost;                // lane i: cost of pixel p4_x, index k0 + i

  // Pixel x = c - r has a result when r <= x <= W-1-r; disparity index k of it is a candidate
  // when its right column x - dmin - k is one too (and k < RANGE).
  wire signed [CB-1:0] p2_x = p2_c - radius_s;
  // lane 0's right column against its bounds, shared by the lanes (lane i's is i less)
  wire signed [CB-1:0] right_low = p2_x - dmin - $signed({5'd0, lane_base}) - radius_s;
  wire signed [CB-1:0] right_high = width_s - 1 - radius_s - (p2_x - dmin - $signed({5'd0, lane_base}));
  reg  [LANES-1:0]     lane_searched;         // lane i's index k0 + i < RANGE, set per pass
  integer q;
  always @(posedge clk) for (q = 0; q < LANES; q = q + 1) lane_searched[q] <= {1'b0, lane_base} + q[7:0] < {1'b0, range};
  // The lanes keep the last HISTORY column sums, more than the widest window (8 up to 7x7).
  localparam integer HISTORY_BITS = MAX_WINDOW < 8 ? 3 : 4;
  reg  [HISTORY_BITS-1:0] history_pointer;    // where column p3_c's sum goes in the lanes' history
  always @(posedge clk) if (pass_run) history_pointer <= history_pointer + 1'b1;
  wire p2_pixel = p2_x >= radius_s && p2_x <= width_s - 1 - radius_s;

  generate
    for (g = 0; g < LANES; g = g + 1) begin : lanes
      sad_lane #(.MAX_WINDOW(MAX_WINDOW), .LANE(g), .HISTORY_BITS(HISTORY_BITS), .CB(CB)) lane (
        .clk(clk), .run(pass_run), .left_rows(p2_left), .left_in(p2_left_in),
        .right_rows(shift_right[g * (FW + 1) +: FW]), .right_valid(shift_right[g * (FW + 1) + FW]),
        .pixel(p2_pixel), .right_low(right_low), .right_high(right_high), .searched(lane_searched[g]),
        .column(p3_c), .window(window), .history_pointer(history_pointer),
        .cost(p4_cost[g * 16 +: 16]));
    end
  endgenerate

  // Between passes the pipeline is flushed: no column, no pixel (a new run's geometry must
  // not make a held column valid).
  localparam signed [CB-1:0] NO_COLUMN = -16;
  always @(posedge clk) begin
    if (!pass_run) begin
      p1_left_in <= 1'b0;
      p1_right_in <= 1'b0;
      p1_c <= NO_COLUMN;
      p2_left_in <= 1'b0;
      p2_c <= NO_COLUMN;
      p3_c <= NO_COLUMN;
      p3_x <= NO_COLUMN;
      p3_pixel <= 1'b0;
      p4_pixel <= 1'b0;
    end else begin
      p1_left_in <= left_in;
      p1_right_in <= right_in;
      p1_c <= c0;
      p2_left <= lb_left_q[FW-1:0] & window_mask;
      p2_left_in <= p1_left_in;
      p2_c <= p1_c;
      shift_right <= {shift_right[(FW+1)*(LANES-1)-1:0], p1_right_in, lb_right_q[FW-1:0] & window_mask};
      p3_c <= p2_c;
      p3_x <= p2_x;
      p3_pixel <= p2_pixel;
      p4_x <= p3_x[10:0];
      p4_xs <= p3_x;
      p4_pixel <= p3_pixel && p3_c >= 0;
    end
  end

  // Selector chain (selector_chain.v): the pixel's stored state in, its state after the
  // pass's LANES disparities out.
  wire [95:0] state_q_even, state_q_odd;
  reg first_pass;                        // pass_index == 0, registered off the selector's path
  always @(posedge clk) first_pass <= pass_index == 6'd0;
  wire [95:0] chain_out;
  /* verilator lint_off UNUSEDSIGNAL */
  wire [10:0] chain_out_x;
  /* verilator lint_on UNUSEDSIGNAL */
  wire        chain_out_valid;
  selector_chain #(.LANES(LANES)) selectors (
    .clk(clk), .costs(p4_cost), .searched(lane_searched), .lane_base(lane_base),
    .state_in(first_pass ? INITIAL_STATE : (p4_x[0] ? state_q_odd : state_q_even)),
    .x_in(p4_x), .valid_in(p4_pixel), .state_out(chain_out), .x_out(chain_out_x),
    .valid_out(chain_out_valid));

  // Right view (right_view_tree.v): the smallest cost of right column rx over the pass's lanes.
  localparam integer LEVELS = LANE_BITS;
  wire [23:0] tree_root;
  wire signed [CB-1:0] rx;
  /* verilator lint_off UNUSEDSIGNAL */
  wire signed [CB-1:0] rx_read;          // rx the cycle before: its stored state is read then
  /* verilator lint_on UNUSEDSIGNAL */
  right_view_tree #(.LANES(LANES), .CB(CB)) right_view (
    .clk(clk), .costs(p4_cost), .x(p4_xs), .dmin(dmin), .lane_base(lane_base), .root(tree_root),
    .column(rx), .column_read(rx_read));
  wire [23:0] right_q_even, right_q_odd;
  wire [23:0] right_stored = rx[0] ? right_q_odd : right_q_even;
  wire right_better = tree_root[23:8] < right_stored[23:8];
  wire [23:0] right_new = right_better ? {tree_root[23:8], {1'b0, lane_base} + tree_root[7:0] + 8'd1} : right_stored;
  wire right_in_row = rx >= 0 && rx < width_s;
  // the root holds token 0's column from pass step 4 + LEVELS on
  /* verilator lint_off WIDTH */
  localparam [11:0] FIRST_RIGHT = 4 + LEVELS;
  /* verilator lint_on WIDTH */

  // ---------------------------------------------------------------- state block RAMs
  // Selector states and right-view states by pixel, even and odd columns apart (the writer
  // reads a pixel pair a cycle).
  reg         st_read;
  reg  [8:0]  st_read_address;
  reg         st_write_even, st_write_odd;
  reg  [8:0]  st_write_address;
  reg  [95:0] st_write_data;
  sdp_ram #(.WIDTH(96), .DEPTH(HALF), .ADDR_BITS(9)) states_even (
    .clk(clk), .write_enable(st_write_even), .write_address(st_write_address), .write_data(st_write_data),
    .read_enable(st_read), .read_address(st_read_address), .read_data(state_q_even));
  sdp_ram #(.WIDTH(96), .DEPTH(HALF), .ADDR_BITS(9)) states_odd (
    .clk(clk), .write_enable(st_write_odd), .write_address(st_write_address), .write_data(st_write_data),
    .read_enable(st_read), .read_address(st_read_address), .read_data(state_q_odd));
  reg         rv_read;
  reg  [8:0]  rv_read_address;
  reg         rv_write_even, rv_write_odd;
  reg  [8:0]  rv_write_address;
  reg  [23:0] rv_write_data;
  sdp_ram #(.WIDTH(24), .DEPTH(HALF), .ADDR_BITS(9)) right_even (
    .clk(clk), .write_enable(rv_write_even), .write_address(rv_write_address), .write_data(rv_write_data),
    .read_enable(rv_read), .read_address(rv_read_address), .read_data(right_q_even));
  sdp_ram #(.WIDTH(24), .DEPTH(HALF), .ADDR_BITS(9)) right_odd (
    .clk(clk), .write_enable(rv_write_odd), .write_address(rv_write_address), .write_data(rv_write_data),
    .read_enable(rv_read), .read_address(rv_read_address), .read_data(right_q_odd));
  localparam [23:0] RIGHT_NONE = {NONE, 8'd0};

  // A pass ends when its last right column and its last pixel state are written.
  // Last right column: token W - 1 + 2 SKEW, then the lanes (4) and the tree (LEVELS); last
  // pixel state: token W - 1 + SKEW, then the lanes and the chain (LANES); a margin of 4.
  localparam integer RIGHT_TAIL = 2 * SKEW + LEVELS + 4, CHAIN_TAIL = SKEW + 4 + LANES;
  localparam integer PASS_TAIL = (RIGHT_TAIL > CHAIN_TAIL ? RIGHT_TAIL : CHAIN_TAIL) + 4;
  /* verilator lint_off WIDTH */
  localparam [11:0] PASS_TAIL12 = PASS_TAIL;
  /* verilator lint_on WIDTH */
  wire [11:0] pass_length = {1'b0, width} + PASS_TAIL12;
  assign pass_done = pass_run && pass_step == pass_length;

  // ---------------------------------------------------------------- writer
  reg  [2:0]  wr_plane;
  reg  [9:0]  wr_pair;
  reg         wr_issued_all;
  reg         a_valid;
  reg  [2:0]  a_plane;
  reg  [9:0]  a_pair;
  reg         out_valid, out_two;
  reg  [31:0] out_data;
  reg  [18:0] out_address, next_address;
  wire writer_enable = phase == S_WRITE && !phase_start && (!out_valid || write_ready);
  assign write_request = out_valid && phase == S_WRITE;
  assign write_address = out_address;
  assign write_data = out_data;
  assign write_two = out_two;
  assign write_done = phase == S_WRITE && !phase_start && wr_issued_all && !a_valid && !compact_busy &&
                      (!out_valid || write_ready);
  wire [31:0] checksum_value;
  fletcher32_unit checksum (
    .clk(clk), .clear(phase == S_CHECK), .add(out_valid && write_ready && phase == S_WRITE),
    .two(out_two), .word0(out_data[15:0]), .word1(out_data[31:16]), .value(checksum_value));

  /* verilator lint_off UNUSEDSIGNAL */
  // Word `plane` of a pixel from its selector state `s` and the right-view state `rv` of the
  // same column; word 1 carries the minimum-SAD flags of the pixel's best cost too.
  function [15:0] result_word(input [2:0] plane, input [95:0] s, input [23:0] rv, input pixel,
                              input [15:0] low, input [15:0] high);
    reg has_best;
    begin
      has_best = pixel && s[7:0] != 8'd0;
      case (plane)
        3'd0: result_word = pixel ? s[15:0] : 16'd0;                 // {second1, best1}
        3'd1: result_word = {6'd0, has_best && s[31:16] > high, has_best && s[31:16] < low, rv[7:0]};
        3'd2: result_word = pixel ? s[31:16] : NONE;
        3'd3: result_word = pixel ? s[47:32] : NONE;
        3'd4: result_word = pixel ? s[63:48] : NONE;
        default: result_word = pixel ? s[79:64] : NONE;
      endcase
    end
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */
  wire [10:0] a_x0 = {a_pair, 1'b0};
  wire [10:0] a_x1 = {a_pair, 1'b1};
  wire a_pixel0 = a_x0 >= {8'd0, radius} && a_x0 <= width - 11'd1 - {8'd0, radius};
  wire a_pixel1 = a_x1 >= {8'd0, radius} && a_x1 <= width - 11'd1 - {8'd0, radius};

  // ---------------------------------------------------------------- compact writer
  // RESULT_WORDS 1: a pixel a cycle through k1 (its selector state read), k2 (the right view at
  // x - d read), then compact_checks (the checks of CHECKS, the subpixel quotient
  // floor((2|num| + den) / (2 den)) saturated at 8, a bit a stage) to one word at k5.
  wire        compact = result_words == 3'd1;
  reg  [10:0] cw_x;                          // next pixel whose state is read
  reg         k1_valid, k2_valid;
  reg  [10:0] k1_x;
  wire [95:0] k1_state = k1_x[0] ? state_q_odd : state_q_even;
  wire [7:0]  k1_best1 = k1_state[7:0];
  wire        k1_pixel = k1_x >= {8'd0, radius} && k1_x <= width - 11'd1 - {8'd0, radius};
  wire signed [CB-1:0] k1_d = dmin + $signed({4'd0, k1_best1}) - 1;
  /* verilator lint_off UNUSEDSIGNAL */
  wire signed [CB-1:0] k1_xr = $signed({1'b0, k1_x}) - k1_d;   // a candidate column where there is a best
  /* verilator lint_on UNUSEDSIGNAL */
  /* verilator lint_off UNUSEDSIGNAL */
  reg  [95:0] k2_state;                      // {last (unused here), plus, minus, second cost, cost, second1, best1}
  /* verilator lint_on UNUSEDSIGNAL */
  reg         k2_has_best, k2_xr_odd;
  reg  signed [CB-1:0] k2_d;
  /* verilator lint_off UNUSEDSIGNAL */
  wire [23:0] k2_view = k2_xr_odd ? right_q_odd : right_q_even;   // {cost (unused here), index1}
  /* verilator lint_on UNUSEDSIGNAL */
  // k2 .. k5: the checks of CHECKS and the subpixel quotient (compact_checks.v)
  wire        checked_valid, checks_busy;
  wire [15:0] checked_word;
  compact_checks #(.CB(CB), .MAX_WINDOW(MAX_WINDOW), .MULTIPLIER(MULTIPLIERS)) pixel_checks (
    .clk(clk), .clear(phase_start && !do_reset && !do_start), .enable(writer_enable && compact),
    .valid(k2_valid), .state(k2_state[79:0]), .has_best(k2_has_best), .d(k2_d), .view1(k2_view[7:0]),
    .checks(w_checks), .lr_max_diff(w_lr_max_diff), .uniqueness_ratio(w_uniqueness_ratio),
    .cost_low(w_cost_low), .cost_high(w_cost_high), .valid_out(checked_valid), .word(checked_word),
    .busy(checks_busy));
  wire        compact_busy = k1_valid || k2_valid || checks_busy;

  // ---------------------------------------------------------------- RAM ports by phase
  always @* begin
    lb_read = 1'b0;
    lb_left_read_address = 10'd0;
    lb_right_read_address = 10'd0;
    lb_write = 1'b0;
    lb_write_address = c_write[9:0];
    lb_left_new = shifted_column(at_left_edge ? win_left[1] : win_left[2], win_left[1],
                                 at_right_edge ? win_left[1] : win_left[0], xsobel, cap);
    lb_right_new = shifted_column(at_left_edge ? win_right[1] : win_right[2], win_right[1],
                                  at_right_edge ? win_right[1] : win_right[0], xsobel, cap);
    st_read = 1'b0;
    st_read_address = 9'd0;
    st_write_even = 1'b0;
    st_write_odd = 1'b0;
    st_write_address = chain_out_x[9:1];
    st_write_data = chain_out;
    rv_read = 1'b0;
    rv_read_address = rx_read[9:1];
    rv_write_even = 1'b0;
    rv_write_odd = 1'b0;
    rv_write_address = rx[9:1];
    rv_write_data = right_new;
    case (phase)
      S_SWEEP: begin
        lb_read = sweep_advance && ingest < width;
        lb_left_read_address = ingest[9:0];
        lb_right_read_address = ingest[9:0];
        lb_write = write_column;
        // every right-view state starts the row as none
        rv_write_even = write_column && !c_write[0];
        rv_write_odd = write_column && c_write[0];
        rv_write_address = c_write[9:1];
        rv_write_data = RIGHT_NONE;
      end
      S_PASS: begin
        lb_read = pass_run;
        lb_left_read_address = c0[9:0];
        lb_right_read_address = cr0[9:0];
        st_read = pass_run;
        st_read_address = p3_x[9:1];
        st_write_even = chain_out_valid && !chain_out_x[0];
        st_write_odd = chain_out_valid && chain_out_x[0];
        rv_read = pass_run;
        rv_write_even = pass_run && right_in_row && !rx[0] && pass_step >= FIRST_RIGHT;
        rv_write_odd = pass_run && right_in_row && rx[0] && pass_step >= FIRST_RIGHT;
      end
      S_WRITE: begin
        st_read = writer_enable;
        st_read_address = compact ? cw_x[9:1] : wr_pair[8:0];
        rv_read = writer_enable;
        rv_read_address = compact ? k1_xr[9:1] : wr_pair[8:0];
      end
      default: begin
      end
    endcase
  end

  // ---------------------------------------------------------------- sequencing
  // Sweep s reads source row clamp(first_row - radius - 1 + s, 0, height - 1) at offset row x
  // stride: the first offset is a product during the checks (run_product); each sweep adds a
  // stride while its row lies inside the image. The first row is at least -1 (first_row >=
  // radius) and below height - 1 (the band ends a radius above the bottom), so only its lower
  // clamp is needed.
  assign check_start = phase == S_CHECK && check_wait == 5'd0;
  wire signed [17:0] first_source = $signed({2'b00, w_first_row}) - $signed({15'd0, radius}) - 18'sd1;
  wire [15:0] first_source_row = first_source < 0 ? 16'd0 : first_source[15:0];
  /* verilator lint_off UNUSEDSIGNAL */
  wire [31:0] first_source_offset;
  /* verilator lint_on UNUSEDSIGNAL */
  run_product #(.WIDTH(16), .MULTIPLIER(MULTIPLIERS)) first_source_product (
    .clk(clk), .start(check_start), .a(first_source_row), .b(w_stride), .product(first_source_offset));
  reg  signed [17:0] source_row;           // first_row - radius - 1 + sweep_index, unclamped
  reg  [18:0] source_offset;               // its clamped row x stride (modulo the SRAM's words)
  wire signed [17:0] next_source_row = source_row + 18'sd1;
  wire next_source_inside = next_source_row >= 18'sd1 && next_source_row <= $signed({2'b00, w_height}) - 18'sd1;
  wire last_row = row_index == w_rows - 16'd1;

  always @(posedge clk) begin
    // the read FIFOs and the request bookkeeping
    if (reset) begin
      phase <= S_IDLE;
      st_busy <= 1'b0; st_done <= 1'b0; st_error <= 1'b0; st_irq <= 1'b0; st_code <= 8'd0;
      irq_enable <= 1'b0;
      r_frame_id <= 16'd0; r_result_frame_id <= 16'd0; r_width <= 16'd0; r_height <= 16'd0;
      r_stride <= 16'd0; r_window <= 16'd0; r_min_disparity <= 16'd0; r_range <= 16'd0;
      r_prefilter <= 16'd0; r_prefilter_cap <= 16'd0; r_first_row <= 16'd0; r_rows <= 16'd0;
      r_result_words <= 16'd0; r_scratch <= 16'd0;
      r_left_lo <= 16'd0; r_left_hi <= 16'd0; r_right_lo <= 16'd0; r_right_hi <= 16'd0;
      r_result_lo <= 16'd0; r_result_hi <= 16'd0; r_cost_low <= 16'd0; r_cost_high <= 16'd0;
      r_checks <= 16'd0; r_lr_max_diff <= 16'd0; r_uniqueness_ratio <= 16'd0;
      r_runs_done <= 16'd0; r_runs_failed <= 16'd0; r_resets <= 16'd0;
      r_checksum <= 32'd0; r_cycles <= 32'd0; r_input_left <= 32'd0; r_input_right <= 32'd0;
      pending <= 5'd0; discard <= 5'd0; answer_right <= 1'b0;
      left_count <= 4'd0; right_count <= 4'd0; left_head <= 3'd0; left_tail <= 3'd0;
      right_head <= 3'd0; right_tail <= 3'd0;
      phase_start <= 1'b0;
    end else begin
      // ---- bus writes
      if (bus_write) begin
        case (bus_address)
          ES_REG_FRAME_ID: r_frame_id <= bus_write_data;
          ES_REG_WIDTH: r_width <= bus_write_data;
          ES_REG_HEIGHT: r_height <= bus_write_data;
          ES_REG_STRIDE: r_stride <= bus_write_data;
          ES_REG_WINDOW: r_window <= bus_write_data;
          ES_REG_MIN_DISPARITY: r_min_disparity <= bus_write_data;
          ES_REG_RANGE: r_range <= bus_write_data;
          ES_REG_PREFILTER: r_prefilter <= bus_write_data;
          ES_REG_PREFILTER_CAP: r_prefilter_cap <= bus_write_data;
          ES_REG_OUTPUT_FIRST_ROW: r_first_row <= bus_write_data;
          ES_REG_OUTPUT_ROWS: r_rows <= bus_write_data;
          ES_REG_RESULT_WORDS: r_result_words <= bus_write_data;
          ES_REG_LEFT_BASE_LO: r_left_lo <= bus_write_data;
          ES_REG_LEFT_BASE_HI: r_left_hi <= bus_write_data;
          ES_REG_RIGHT_BASE_LO: r_right_lo <= bus_write_data;
          ES_REG_RIGHT_BASE_HI: r_right_hi <= bus_write_data;
          ES_REG_RESULT_BASE_LO: r_result_lo <= bus_write_data;
          ES_REG_RESULT_BASE_HI: r_result_hi <= bus_write_data;
          ES_REG_SCRATCH: r_scratch <= bus_write_data;
          ES_REG_COST_LOW: r_cost_low <= bus_write_data;
          ES_REG_COST_HIGH: r_cost_high <= bus_write_data;
          ES_REG_CHECKS: r_checks <= bus_write_data;
          ES_REG_LR_MAX_DIFF: r_lr_max_diff <= bus_write_data;
          ES_REG_UNIQUENESS_RATIO: r_uniqueness_ratio <= bus_write_data;
          default: begin
          end
        endcase
      end
      if (control_write) begin
        irq_enable <= bus_write_data[ES_CONTROL_IRQ_ENABLE_BIT];
        if (bus_write_data[ES_CONTROL_IRQ_ACK_BIT]) st_irq <= 1'b0;
      end
      if (do_reset) begin
        phase <= S_IDLE;
        st_busy <= 1'b0; st_done <= 1'b0; st_error <= 1'b0; st_irq <= 1'b0; st_code <= 8'd0;
        r_resets <= r_resets + 16'd1;
        discard <= pending + (request_taken ? 5'd1 : 5'd0) - (read_valid ? 5'd1 : 5'd0);
        answer_right <= 1'b0;
        left_count <= 4'd0; right_count <= 4'd0; left_head <= 3'd0; left_tail <= 3'd0;
        right_head <= 3'd0; right_tail <= 3'd0;
      end
      if (do_start) begin
        // the run's copy of the registers (this cycle's bus write not included: CONTROL only)
        w_width <= r_width; w_height <= r_height; w_stride <= r_stride; w_window <= r_window;
        w_min_disparity <= r_min_disparity; w_range <= r_range; w_prefilter <= r_prefilter;
        w_cap <= r_prefilter_cap; w_first_row <= r_first_row; w_rows <= r_rows;
        w_result_words <= r_result_words; w_frame_id <= r_frame_id;
        w_cost_low <= r_cost_low; w_cost_high <= r_cost_high;
        w_checks <= r_checks; w_lr_max_diff <= r_lr_max_diff; w_uniqueness_ratio <= r_uniqueness_ratio;
        w_left <= {r_left_hi, r_left_lo}; w_right <= {r_right_hi, r_right_lo};
        w_result <= {r_result_hi, r_result_lo};
        phase <= S_CHECK;
        check_wait <= 5'd0;
        st_busy <= 1'b1; st_done <= 1'b0; st_error <= 1'b0; st_code <= 8'd0;
        st_irq <= 1'b0;
        r_cycles <= 32'd0;
      end else if (!do_reset) begin
        if (st_busy) r_cycles <= r_cycles + 32'd1;
        phase_start <= 1'b0;
        case (phase)
          S_CHECK: begin
            check_wait <= check_wait + 5'd1;
            if (check_wait == CHECKED) begin
              if (check_code != ES_ERROR_NONE) begin
                phase <= S_IDLE;
                st_busy <= 1'b0; st_error <= 1'b1; st_code <= check_code;
                r_runs_failed <= r_runs_failed + 16'd1;
                if (irq_enable) st_irq <= 1'b1;
              end else begin
                phase <= S_SWEEP;
                phase_start <= 1'b1;
                sweep_index <= 16'd0;
                source_row <= first_source;
                source_offset <= first_source_offset[18:0];
                row_index <= 16'd0;
                next_address <= w_result[18:0];
              end
            end
          end
          S_SWEEP: if (sweep_done) begin
            sweep_index <= sweep_index + 16'd1;
            source_row <= next_source_row;
            if (next_source_inside) source_offset <= source_offset + {3'd0, w_stride};
            phase_start <= 1'b1;
            if (sweep_index + 16'd1 < fill_sweeps) begin
              phase <= S_SWEEP;
            end else begin
              phase <= S_PASS;
              pass_index <= 6'd0;
            end
          end
          S_PASS: if (pass_done) begin
            phase_start <= 1'b1;
            if (pass_index + 6'd1 < passes) begin
              pass_index <= pass_index + 6'd1;
            end else begin
              phase <= S_WRITE;
            end
          end
          S_WRITE: if (write_done) begin
            phase_start <= 1'b1;
            if (last_row) begin
              phase <= S_FLUSH;
            end else begin
              row_index <= row_index + 16'd1;
              phase <= S_SWEEP;
            end
          end
          S_FLUSH: if (write_idle) begin
            phase <= S_IDLE;
            st_busy <= 1'b0; st_done <= 1'b1;
            r_checksum <= checksum_value;
            r_input_left <= input_left_value;
            r_input_right <= input_right_value;
            r_result_frame_id <= w_frame_id;
            r_runs_done <= r_runs_done + 16'd1;
            if (irq_enable) st_irq <= 1'b1;
          end
          default: begin
          end
        endcase
      end

      // ---- phase set-up (the cycle after a phase begins)
      if (phase_start && !do_reset && !do_start) begin
        request_word <= 10'd0;
        request_right <= 1'b0;
        pairs_ahead <= 4'd0;
        ingest <= 11'd0;
        s1_valid <= 1'b0;
        win_valid <= 2'd0;
        pass_step <= 12'd0;
        lane_base <= lane_base_of(pass_index);
        wr_plane <= 3'd0;
        wr_pair <= 10'd0;
        wr_issued_all <= 1'b0;
        a_valid <= 1'b0;
        cw_x <= 11'd0;
        k1_valid <= 1'b0; k2_valid <= 1'b0;
        out_valid <= 1'b0;
        left_row_base <= w_left[18:0] + source_offset;
        right_row_base <= w_right[18:0] + source_offset;
      end

      // ---- sweep: requests, answers, ingest
      if (!do_reset) begin
        if (request_taken) begin
          request_right <= !request_right;
          if (request_right) request_word <= request_word + 10'd1;
          if (!request_right) pairs_ahead <= pairs_ahead + 4'd1 - {3'd0, pop};
          else pairs_ahead <= pairs_ahead - {3'd0, pop};
        end else if (pop) begin
          pairs_ahead <= pairs_ahead - 4'd1;
        end
        pending <= pending + (request_taken ? 5'd1 : 5'd0) - (read_valid ? 5'd1 : 5'd0);
        if (read_valid && discard != 5'd0) discard <= discard - 5'd1;
        if (answer) begin
          answer_right <= !answer_right;
          if (answer_right) begin
            fifo_right[right_tail] <= read_data;
            right_tail <= right_tail + 3'd1;
          end else begin
            fifo_left[left_tail] <= read_data;
            left_tail <= left_tail + 3'd1;
          end
        end
        left_count <= left_count + {3'd0, answer && !answer_right} - {3'd0, pop};
        right_count <= right_count + {3'd0, answer && answer_right} - {3'd0, pop};
        if (pop) begin
          left_head <= left_head + 3'd1;
          right_head <= right_head + 3'd1;
          hold_left <= left_word;
          hold_right <= right_word;
        end
        if (sweep_advance) begin
          ingest <= ingest + 11'd1;
          s1_valid <= ingest <= width;
          s1_column <= ingest;
          s1_left <= ingest[0] ? left_word[15:8] : left_word[7:0];
          s1_right <= ingest[0] ? right_word[15:8] : right_word[7:0];
          win_left[0] <= {s1_left, lb_left_q};
          win_right[0] <= {s1_right, lb_right_q};
          win_left[1] <= win_left[0];
          win_right[1] <= win_right[0];
          win_left[2] <= win_left[1];
          win_right[2] <= win_right[1];
          win_valid <= {win_valid[0], s1_valid};
          win_column[0] <= s1_column;
          win_column[1] <= win_column[0];
          at_left_edge <= win_column[0] == 11'd0;
          at_right_edge <= win_column[0] == last_column;
        end
        if (!pass_run || pass_done) pass_step <= 12'd0;
        else pass_step <= pass_step + 12'd1;
        // ---- writer
        if (writer_enable && compact) begin
          // issue: pixel cw_x's state is read
          k1_valid <= !wr_issued_all;
          k1_x <= cw_x;
          if (!wr_issued_all) begin
            if (cw_x + 11'd1 < width) cw_x <= cw_x + 11'd1;
            else wr_issued_all <= 1'b1;
          end
          // k1: the state; the right view at x - d is read
          k2_valid <= k1_valid;
          k2_state <= k1_state;
          k2_has_best <= k1_pixel && k1_best1 != 8'd0;
          k2_xr_odd <= k1_xr[0];
          k2_d <= k1_d;
          // k2 .. k5 in compact_checks; the word goes out
          out_valid <= checked_valid;
          if (checked_valid) begin
            out_two <= 1'b0;
            out_data <= {16'd0, checked_word};
            out_address <= next_address;
            next_address <= next_address + 19'd1;
          end
        end else if (writer_enable) begin
          a_valid <= !wr_issued_all;
          a_plane <= wr_plane;
          a_pair <= wr_pair;
          if (!wr_issued_all) begin
            if (wr_pair + 10'd1 < pairs) begin
              wr_pair <= wr_pair + 10'd1;
            end else begin
              wr_pair <= 10'd0;
              if (wr_plane + 3'd1 < result_words) wr_plane <= wr_plane + 3'd1;
              else wr_issued_all <= 1'b1;
            end
          end
          out_valid <= a_valid;
          if (a_valid) begin
            out_two <= a_x1 < width;
            out_data <= {result_word(a_plane, state_q_odd, right_q_odd, a_pixel1, w_cost_low, w_cost_high),
                         result_word(a_plane, state_q_even, right_q_even, a_pixel0, w_cost_low, w_cost_high)};
            out_address <= next_address;
            next_address <= next_address + (a_x1 < width ? 19'd2 : 19'd1);
          end
        end
      end
    end
  end

  // ---------------------------------------------------------------- bus reads
  wire [15:0] status_word = {st_code, 4'd0, st_irq, st_error, st_done, st_busy};
  always @(posedge clk) begin
    if (bus_read) begin
      case (bus_address)
        ES_REG_IDENTITY_MAGIC: bus_read_data <= ES_MAGIC;
        ES_REG_IDENTITY_VERSION: bus_read_data <= ES_VERSION;
        ES_REG_CAPABILITIES: bus_read_data <= 16'd1 << ES_CAPABILITIES_PREFILTER_NONE_BIT |
                                              16'd1 << ES_CAPABILITIES_PREFILTER_XSOBEL_BIT |
                                              16'd1 << ES_CAPABILITIES_RIGHT_VIEW_BIT |
                                              16'd1 << ES_CAPABILITIES_SECOND_BEST_BIT |
                                              16'd1 << ES_CAPABILITIES_NEIGHBOUR_COSTS_BIT |
                                              16'd1 << ES_CAPABILITIES_COST_FLAGS_BIT |
                                              16'd1 << ES_CAPABILITIES_COMPACT_BIT;
        ES_REG_LIMIT_MAX_WIDTH: bus_read_data <= MAX_WIDTH16;
        ES_REG_LIMIT_MAX_RANGE: bus_read_data <= MAX_RANGE16;
        ES_REG_LIMIT_WINDOWS: bus_read_data <= windows_mask(MAX_WINDOW);
        ES_REG_LIMIT_PARALLEL: bus_read_data <= LANES16;
        ES_REG_CONTROL: bus_read_data <= {13'd0, irq_enable, 2'd0};
        ES_REG_STATUS: bus_read_data <= status_word;
        ES_REG_FRAME_ID: bus_read_data <= r_frame_id;
        ES_REG_RESULT_FRAME_ID: bus_read_data <= r_result_frame_id;
        ES_REG_WIDTH: bus_read_data <= r_width;
        ES_REG_HEIGHT: bus_read_data <= r_height;
        ES_REG_STRIDE: bus_read_data <= r_stride;
        ES_REG_WINDOW: bus_read_data <= r_window;
        ES_REG_MIN_DISPARITY: bus_read_data <= r_min_disparity;
        ES_REG_RANGE: bus_read_data <= r_range;
        ES_REG_PREFILTER: bus_read_data <= r_prefilter;
        ES_REG_PREFILTER_CAP: bus_read_data <= r_prefilter_cap;
        ES_REG_OUTPUT_FIRST_ROW: bus_read_data <= r_first_row;
        ES_REG_OUTPUT_ROWS: bus_read_data <= r_rows;
        ES_REG_RESULT_WORDS: bus_read_data <= r_result_words;
        ES_REG_LEFT_BASE_LO: bus_read_data <= r_left_lo;
        ES_REG_LEFT_BASE_HI: bus_read_data <= r_left_hi;
        ES_REG_RIGHT_BASE_LO: bus_read_data <= r_right_lo;
        ES_REG_RIGHT_BASE_HI: bus_read_data <= r_right_hi;
        ES_REG_RESULT_BASE_LO: bus_read_data <= r_result_lo;
        ES_REG_RESULT_BASE_HI: bus_read_data <= r_result_hi;
        ES_REG_RESULT_CHECKSUM_LO: bus_read_data <= r_checksum[15:0];
        ES_REG_RESULT_CHECKSUM_HI: bus_read_data <= r_checksum[31:16];
        ES_REG_INPUT_CHECKSUM_LEFT_LO: bus_read_data <= r_input_left[15:0];
        ES_REG_INPUT_CHECKSUM_LEFT_HI: bus_read_data <= r_input_left[31:16];
        ES_REG_INPUT_CHECKSUM_RIGHT_LO: bus_read_data <= r_input_right[15:0];
        ES_REG_INPUT_CHECKSUM_RIGHT_HI: bus_read_data <= r_input_right[31:16];
        ES_REG_CYCLES_LO: bus_read_data <= r_cycles[15:0];
        ES_REG_CYCLES_HI: bus_read_data <= r_cycles[31:16];
        ES_REG_RUNS_DONE: bus_read_data <= r_runs_done;
        ES_REG_RUNS_FAILED: bus_read_data <= r_runs_failed;
        ES_REG_RESETS: bus_read_data <= r_resets;
        ES_REG_SCRATCH: bus_read_data <= r_scratch;
        ES_REG_COST_LOW: bus_read_data <= r_cost_low;
        ES_REG_COST_HIGH: bus_read_data <= r_cost_high;
        ES_REG_CHECKS: bus_read_data <= r_checks;
        ES_REG_LR_MAX_DIFF: bus_read_data <= r_lr_max_diff;
        ES_REG_UNIQUENESS_RATIO: bus_read_data <= r_uniqueness_ratio;
        default: bus_read_data <= 16'd0;   // the camera block answers its own registers
      endcase
    end
  end
  function [15:0] windows_mask(input integer largest);
    integer w;
    begin
      windows_mask = 16'd0;
      for (w = 3; w <= 15; w = w + 2) if (w <= largest) windows_mask = windows_mask | (16'd1 << (w / 2));
    end
  endfunction
endmodule
`default_nettype wire
