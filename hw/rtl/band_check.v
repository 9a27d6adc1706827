// Why the core refuses a run (ES_ERROR_NONE when it can run): the checks of
// src/backends/fpga/sad_core_model.cpp's checkBand, in its order, on the registers latched at
// START. `start` the cycle after the registers are latched; `code` holds the answer 18 cycles
// after it: the products (input and result words) in 16 (run_product), then the comparisons,
// registered.
`default_nettype none
module band_check #(
  parameter integer MAX_WIDTH = 640,
  parameter integer MIN_WINDOW = 3,
  parameter integer MAX_WINDOW = 11,
  parameter integer MAX_RANGE = 128,
  parameter integer MIN_MIN_DISPARITY = -128,
  parameter integer MAX_MAX_DISPARITY = 255,
  parameter integer SRAM_WORDS = 524288,
  parameter integer MULTIPLIER = 1       // the part has multipliers (run_product)
) (
  input  wire        clk,
  input  wire        start,
  input  wire [15:0] width, height, stride, window, min_disparity, range, prefilter,
  input  wire [15:0] prefilter_cap, output_first_row, output_rows, result_words,
  input  wire [15:0] checks, lr_max_diff, uniqueness_ratio,
  input  wire [31:0] left_base, right_base, result_base,
  output reg  [7:0]  code
);
/* verilator lint_off UNUSEDPARAM */
`include "fpga_interface.vh"
/* verilator lint_on UNUSEDPARAM */
  /* verilator lint_off WIDTH */
  localparam [15:0] MIN_WINDOW16 = MIN_WINDOW, MAX_WINDOW16 = MAX_WINDOW, MAX_WIDTH16 = MAX_WIDTH;
  localparam [15:0] MAX_RANGE16 = MAX_RANGE;
  localparam signed [17:0] MIN_DMIN = MIN_MIN_DISPARITY, MAX_DMAX = MAX_MAX_DISPARITY;
  localparam [15:0] WORDS_ALL = ES_RESULT_WORDS, WORDS_FEW = ES_RESULT_WORDS_WITHOUT_NEIGHBOUR_COSTS;
  localparam [34:0] SRAM35 = SRAM_WORDS;
  /* verilator lint_on WIDTH */
  // The sizes of the buffers, 16 cycles after start.
  wire [31:0] input_words;
  wire [31:0] row_pixels;
  run_product #(.WIDTH(16), .MULTIPLIER(MULTIPLIER)) input_size (
    .clk(clk), .start(start), .a(stride), .b(height), .product(input_words));
  run_product #(.WIDTH(16), .MULTIPLIER(MULTIPLIER)) result_size (
    .clk(clk), .start(start), .a(output_rows), .b(width), .product(row_pixels));
  wire [34:0] result_words_total = result_words == 16'd6 ? {3'd0, row_pixels} * 35'd6
                                 : result_words == 16'd1 ? {3'd0, row_pixels} : {1'b0, row_pixels, 2'b00};

  /* verilator lint_off UNUSEDSIGNAL */
  wire [16:0] half = {1'b0, width} + 17'd1;
  /* verilator lint_on UNUSEDSIGNAL */
  wire [15:0] radius = {1'b0, window[15:1]};
  wire signed [17:0] dmin = {{2{min_disparity[15]}}, min_disparity};
  wire signed [17:0] dmax = dmin + $signed({2'b00, range}) - 18'sd1;
  wire [17:0] rows_end = {2'b00, output_first_row} + {2'b00, output_rows};
  wire signed [17:0] last_allowed = $signed({2'b00, height}) - $signed({2'b00, radius});

  wire bad_window = window < MIN_WINDOW16 || window > MAX_WINDOW16 || !window[0];
  wire bad_geometry = width < window || width > MAX_WIDTH16 || height < window ||
                      stride < half[16:1] || output_rows < 16'd1 ||
                      output_first_row < radius || $signed(rows_end) > last_allowed;
  wire bad_range = range < 16'd1 || range > MAX_RANGE16 || dmin < MIN_DMIN ||
                   dmax > MAX_DMAX;
  wire bad_prefilter = prefilter > 16'd1 ||
                       (prefilter == 16'd1 && (prefilter_cap < 16'd1 || prefilter_cap > 16'd63));
  wire bad_result_words = result_words != WORDS_ALL && result_words != WORDS_FEW && result_words != 16'd1;
  // The compact mode's checks: the fields CHECKS has, a subpixel method 0..2, a tolerance of at
  // most 255 pixels and a uniqueness ratio of at most 10.
  /* verilator lint_off WIDTH */
  localparam [15:0] MAX_RATIO = 10 * ES_UNIQUENESS_ONE;
  /* verilator lint_on WIDTH */
  wire bad_checks = result_words == 16'd1 &&
                    ((checks & ~16'h0037) != 16'd0 || checks[5:4] == 2'd3 || lr_max_diff > 16'd255 ||
                     uniqueness_ratio > MAX_RATIO);

  function within_sram(input [31:0] base, input [34:0] words);
    within_sram = {3'd0, base} + words <= SRAM35;
  endfunction
  function apart(input [31:0] a, input [34:0] na, input [31:0] b, input [34:0] nb);
    apart = {3'd0, a} + na <= {3'd0, b} || {3'd0, b} + nb <= {3'd0, a};
  endfunction
  wire [34:0] in_words = {3'd0, input_words};
  wire bad_memory = !within_sram(left_base, in_words) || !within_sram(right_base, in_words) ||
                    !within_sram(result_base, result_words_total) ||
                    !apart(result_base, result_words_total, left_base, in_words) ||
                    !apart(result_base, result_words_total, right_base, in_words);

  always @(posedge clk) begin
    code <= bad_window       ? ES_ERROR_BAD_WINDOW
          : bad_geometry     ? ES_ERROR_BAD_GEOMETRY
          : bad_range        ? ES_ERROR_BAD_RANGE
          : bad_prefilter    ? ES_ERROR_BAD_PREFILTER
          : bad_result_words ? ES_ERROR_BAD_RESULT_WORDS
          : bad_checks       ? ES_ERROR_BAD_CHECKS
          : bad_memory       ? ES_ERROR_BAD_MEMORY
                             : ES_ERROR_NONE;
  end
endmodule
`default_nettype wire
