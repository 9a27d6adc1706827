// One stage of the selector chain: feeds the cost of disparity index `index` to the state of
// one pixel, as src/backends/fpga/sad_core_model.cpp's Selector::feed does. Indices are held
// as 1 + index (0: none), the encoding of the result words. The chain has one stage per SAD
// lane; a pixel's state passes a stage a cycle, so the costs of a pixel need not be compared
// in one cycle: this is the selector that keeps ties on the smallest disparity and the second
// best outside best +- 1 without a comparison tree.
`default_nettype none
module selector_stage (
  input  wire        clk,
  input  wire        feed,          // index < RANGE: the cost belongs to the search
  input  wire [7:0]  index1,        // 1 + disparity index of the cost
  input  wire [15:0] cost,          // 16'hFFFF: no candidate
  input  wire [95:0] state_in,      // {last, cost_plus, cost_minus, second_cost, best_cost, second1, best1}
  input  wire [10:0] x_in,
  input  wire        valid_in,
  output reg  [95:0] state_out,
  output reg  [10:0] x_out,
  output reg         valid_out
);
  localparam [15:0] NONE = 16'hFFFF;
  wire [7:0]  best1 = state_in[7:0];
  wire [7:0]  second1 = state_in[15:8];
  wire [15:0] best_cost = state_in[31:16];
  wire [15:0] second_cost = state_in[47:32];
  wire [15:0] cost_minus = state_in[63:48];
  wire [15:0] cost_plus = state_in[79:64];
  wire [15:0] last = state_in[95:80];

  // the cost's index is the one after the best's (both conditions below ask it)
  wire next_to_best = best1 + 8'd1 == index1;
  reg [7:0]  n_best1, n_second1;
  reg [15:0] n_best_cost, n_second_cost, n_cost_minus, n_cost_plus, n_last;
  always @* begin
    n_best1 = best1;
    n_second1 = second1;
    n_best_cost = best_cost;
    n_second_cost = second_cost;
    n_cost_minus = cost_minus;
    n_cost_plus = cost_plus;
    n_last = last;
    if (feed) begin
      if (cost != NONE && (best1 == 8'd0 || cost < best_cost)) begin
        if (best1 != 8'd0) begin
          if (next_to_best) begin
            // the new best is next to the old one: the old best is excluded, best - 1 competes
            if (cost_minus != NONE && (second1 == 8'd0 || cost_minus < second_cost ||
                                       (cost_minus == second_cost && best1 <= second1))) begin
              n_second1 = best1 - 8'd1;
              n_second_cost = cost_minus;
            end
          end else begin
            n_second1 = best1;
            n_second_cost = best_cost;
          end
        end
        n_cost_minus = last;
        n_best1 = index1;
        n_best_cost = cost;
        n_cost_plus = NONE;
      end else if (best1 != 8'd0 && next_to_best) begin
        n_cost_plus = cost;
      end else if (best1 != 8'd0 && cost != NONE && (second1 == 8'd0 || cost < second_cost)) begin
        n_second1 = index1;
        n_second_cost = cost;
      end
      n_last = cost;
    end
  end
  always @(posedge clk) begin
    state_out <= {n_last, n_cost_plus, n_cost_minus, n_second_cost, n_best_cost, n_second1, n_best1};
    x_out <= x_in;
    valid_out <= valid_in;
  end
endmodule
`default_nettype wire
