// A simple dual-port RAM (one write port, one registered read port with enable): the pattern
// every FPGA tool infers as block RAM, so the core needs no vendor primitive. A read of the
// address being written returns the old word; the core never reads what it writes that cycle.
`default_nettype none
module sdp_ram #(
  parameter integer WIDTH = 16,
  parameter integer DEPTH = 1024,
  parameter integer ADDR_BITS = 10
) (
  input  wire                 clk,
  input  wire                 write_enable,
  input  wire [ADDR_BITS-1:0] write_address,
  input  wire [WIDTH-1:0]     write_data,
  input  wire                 read_enable,
  input  wire [ADDR_BITS-1:0] read_address,
  output reg  [WIDTH-1:0]     read_data
);
  reg [WIDTH-1:0] memory [0:DEPTH-1];
  always @(posedge clk) begin
    if (write_enable) memory[write_address] <= write_data;
    if (read_enable) read_data <= memory[read_address];
  end
endmodule
`default_nettype wire
