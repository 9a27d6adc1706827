// The compact mode's checks and subpixel refinement (RESULT_WORDS 1): a pixel's selector
// state and the right view at x - d in, one result word out three cycles later, a pixel a
// cycle, as src/backends/fpga/sad_core_model.cpp's compactWord computes it:
//   stage 2 (the inputs): the left-right and cost-threshold checks, the quotient's operands and
//     its first bit (8: saturated), the uniqueness product (or its first part);
//   stage 3: the quotient's bit 4;
//   stage 4: the quotient's bit 2 and the uniqueness test;
//   stage 5 (`word`): the quotient's bit 1 and the word.
// The uniqueness test second x 4096 < best x (4096 + UNIQUENESS_RATIO): on a part with
// multipliers (MULTIPLIER 1) one product in stage 2; on a part without (iCE40) the product over
// stages 2 to 4, a third of the factor's bits each (arrays of adders as wide as a best cost:
// COST_BITS, the largest SAD of the widest window).
`default_nettype none
module compact_checks #(
  parameter integer CB = 12,            // disparity arithmetic, signed
  parameter integer MAX_WINDOW = 11,    // the widest window: a best cost is at most its area x 255
  parameter integer MULTIPLIER = 1      // the part has multipliers
) (
  input  wire                 clk,
  input  wire                 clear,    // a new phase: the stages hold no pixel
  input  wire                 enable,   // the writer advances
  input  wire                 valid,
  input  wire [79:0]          state,    // {plus, minus, second cost, cost, second1, best1}
  input  wire                 has_best, // the pixel has a result and a best
  input  wire signed [CB-1:0] d,        // its disparity, dmin + best index
  input  wire [7:0]           view1,    // the right view's 1 + index at x - d (0: none)
  input  wire [15:0]          checks,   // CHECKS
  input  wire [15:0]          lr_max_diff,
  input  wire [15:0]          uniqueness_ratio,
  input  wire [15:0]          cost_low,
  input  wire [15:0]          cost_high,
  output reg                  valid_out,
  output wire [15:0]          word,
  output wire                 busy      // a pixel in stages 3 .. 5
);
/* verilator lint_off UNUSEDPARAM */
`include "fpga_interface.vh"
/* verilator lint_on UNUSEDPARAM */
  localparam [15:0] NONE = ES_NO_COST;
  localparam integer COST_BITS = $clog2(MAX_WINDOW * MAX_WINDOW * 255 + 1);   // a SAD fits
  localparam integer PRODUCT_BITS = COST_BITS + 16;
  wire [7:0]  best1 = state[7:0], second1 = state[15:8];
  wire [15:0] cost = state[31:16];
  /* verilator lint_off UNUSEDSIGNAL */
  wire [15:0] second_cost = state[47:32];    // a SAD (COST_BITS) where there is a second
  /* verilator lint_on UNUSEDSIGNAL */
  wire [15:0] minus = state[63:48], plus = state[79:64];
  wire signed [8:0] lr = $signed({1'b0, view1}) - $signed({1'b0, best1});
  wire [8:0]  lr_abs = lr < 0 ? -lr : lr;
  wire        lr_fail = checks[ES_CHECKS_LEFT_RIGHT_BIT] && (view1 == 8'd0 || {7'd0, lr_abs} > lr_max_diff);
  wire        cost_fail = checks[ES_CHECKS_COST_THRESHOLDS_BIT] && (cost < cost_low || cost > cost_high);
  wire [15:0] factor = 16'd4096 + uniqueness_ratio;   // at most 45056, the same all the run
  wire        unique_on = checks[ES_CHECKS_UNIQUENESS_BIT] && second1 != 8'd0;
  wire [1:0]  method = checks[ES_CHECKS_SUBPIXEL_BIT +: 2];
  // The neighbours' costs are at least the best's (it is their minimum): the operands are
  // unsigned, den = 2 (max(cm, cp) - c) (equiangular) or 2 (cm + cp - 2c) (parabola), below
  // 2^18; num = 16 (cm - cp), |num| below 2^20; the dividend 2 |num| + den below 2^22.
  wire        minus_larger = minus > plus;
  wire [17:0] den = method == 2'd1 ? {1'b0, (minus_larger ? minus : plus) - cost, 1'b0}
                                   : {({1'b0, minus} + {1'b0, plus} - {cost, 1'b0}), 1'b0};
  wire [15:0] step = minus_larger ? minus - plus : plus - minus;   // |cm - cp|
  wire        refine = method != 2'd0 && minus != NONE && plus != NONE && den != 18'd0;
  wire [COST_BITS-1:0] best = cost[COST_BITS-1:0];   // where there is a best, a SAD
  /* verilator lint_off WIDTH */
  function [PRODUCT_BITS-1:0] partial(input [COST_BITS-1:0] c, input [5:0] f, input integer shift);
    partial = ({{16{1'b0}}, c} * f) << shift;
  endfunction
  /* verilator lint_on WIDTH */
  reg         k3_valid, k4_valid;
  reg         k3_ok, k4_ok, k5_ok, k3_refine, k4_refine, k5_refine, k3_negative, k4_negative, k5_negative;
  reg  signed [15:0] k3_base, k4_base, k5_base;
  reg  [22:0] k3_n, k4_n, k5_n;              // the dividend left
  reg  [18:0] k3_d2, k4_d2, k5_d2;           // 2 den
  reg  [3:0]  k4_q, k5_q;
  reg         k5_unique_fail;
  // the uniqueness test's answer at stage 5
  generate
    if (MULTIPLIER != 0) begin : one_product
      reg k3_unique_fail, k4_unique_fail;
      always @(posedge clk) if (!clear && enable) begin
        k3_unique_fail <= unique_on && {4'd0, second_cost[COST_BITS-1:0], 12'd0} < {{16{1'b0}}, best} * factor;
        k4_unique_fail <= k3_unique_fail;
        k5_unique_fail <= k4_unique_fail;
      end
    end else begin : three_partial_products
      // the operands and the product so far (best x the factor's low bits) along the stages
      reg                    k3_unique_on, k4_unique_on;
      reg  [COST_BITS-1:0]    k3_best, k4_best, k3_second, k4_second;
      reg  [PRODUCT_BITS-1:0] k3_product, k4_product;
      wire [PRODUCT_BITS-1:0] k4_scaled = k4_product + partial(k4_best, {2'd0, factor[15:12]}, 12);
      always @(posedge clk) if (!clear && enable) begin
        k3_unique_on <= unique_on;
        k3_best <= best;
        k3_second <= second_cost[COST_BITS-1:0];
        k3_product <= partial(best, factor[5:0], 0);
        k4_unique_on <= k3_unique_on;
        k4_best <= k3_best;
        k4_second <= k3_second;
        k4_product <= k3_product + partial(k3_best, factor[11:6], 6);
        k5_unique_fail <= k4_unique_on && {4'd0, k4_second, 12'd0} < k4_scaled;
      end
    end
  endgenerate
  wire [3:0]  k5_quotient = k5_q + (k5_n >= {4'd0, k5_d2} && k5_q != 4'd8 ? 4'd1 : 4'd0);
  wire signed [15:0] k5_offset = k5_refine ? (k5_negative ? -$signed({12'd0, k5_quotient}) : $signed({12'd0, k5_quotient})) : 16'sd0;
  assign word = k5_ok && !k5_unique_fail ? k5_base + k5_offset : ES_COMPACT_INVALID;
  assign busy = k3_valid || k4_valid || valid_out;
  always @(posedge clk) begin
    if (clear) begin
      k3_valid <= 1'b0; k4_valid <= 1'b0; valid_out <= 1'b0;
    end else if (enable) begin
      // stage 2: the checks, the quotient's operands (and the product's first part)
      k3_valid <= valid;
      k3_ok <= has_best && !lr_fail && !cost_fail;
      k3_refine <= refine;
      k3_negative <= !minus_larger && minus != plus;  // num = 16 (cm - cp) < 0
      k3_base <= {d[11:0], 4'd0};  // d x 16
      k3_n <= {2'd0, step, 5'd0} + {5'd0, den};
      k3_d2 <= {den, 1'b0};
      // stage 3: 8 (saturated) or 4
      k4_valid <= k3_valid;
      k4_ok <= k3_ok; k4_refine <= k3_refine; k4_negative <= k3_negative; k4_base <= k3_base;
      k4_d2 <= k3_d2;
      if (k3_n >= {1'b0, k3_d2, 3'b000}) begin
        k4_q <= 4'd8; k4_n <= 23'd0;
      end else if (k3_n >= {2'd0, k3_d2, 2'b00}) begin
        k4_q <= 4'd4; k4_n <= k3_n - {2'd0, k3_d2, 2'b00};
      end else begin
        k4_q <= 4'd0; k4_n <= k3_n;
      end
      // stage 4: 2, and the uniqueness test
      valid_out <= k4_valid;
      k5_ok <= k4_ok; k5_refine <= k4_refine; k5_negative <= k4_negative; k5_base <= k4_base;
      k5_d2 <= k4_d2;
      if (k4_q != 4'd8 && k4_n >= {3'd0, k4_d2, 1'b0}) begin
        k5_q <= k4_q + 4'd2; k5_n <= k4_n - {3'd0, k4_d2, 1'b0};
      end else begin
        k5_q <= k4_q; k5_n <= k4_n;
      end
    end
  end
endmodule
`default_nettype wire
