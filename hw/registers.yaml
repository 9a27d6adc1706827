# The FPGA stereo device of embedded_stereo: the one description of its registers, memory
# layout, result words, limits and timing model. hw/generate_interface.py turns it into the
# C++ header the driver uses (embedded_stereo/hw/fpga_interface.h, at build time), the Verilog
# include of the RTL core (fpga_interface.vh, at build time) and docs/fpga_interface.md
# (committed; test/backends/fpga_interface_test.cpp fails when any of them disagrees with
# this file). Never edit the generated files: edit this one.
#
# Modelled on the Eyebot M6 (thesis 2.4-2.5): the CPU reaches the FPGA through 32 device IDs
# of a 20-bit address space, each a 64 KB region of 16-bit words; the FPGA's 1 MB external
# SRAM holds 2^19 words of 18 bits, of which the CPU and the core use the low 16 (data) bits.

device:
  name: embedded_stereo SAD core
  magic: 0x5AD5            # IDENTITY_MAGIC: anything else is not this device
  version: 3               # IDENTITY_VERSION: the driver accepts exactly this version (2: INPUT_CHECKSUM_*; 3: camera line checksums, bands matched in the frame buffers)
  device_id: 12            # the M6 CPU bus device ID the core answers on (0..31)
  register_words: 32768    # the device's 64 KB region of 16-bit words
  sram_words: 524288       # external SRAM, 18-bit words (16 data bits + 2 parity bits)
  sram_word_bits: 18

# What the core can do; derived from the S3E500's resources in docs/fpga_interface.md.
limits:
  max_width: 640           # line buffers in block RAM (see the derivation)
  min_window: 3
  max_window: 11           # odd sizes 3..11
  max_range: 128           # disparities searched per pixel
  min_min_disparity: -128
  max_max_disparity: 255
  parallel_disparities: 4  # SAD lanes: disparities costed per logic cycle (what fits the S3E500, docs/fpga_core.md)
  prefilters: [none, xsobel]

# Synthesis configurations of the same RTL (hw/synth.sh FAMILY): the M6's Spartan-3E, the
# device this file describes (limits.parallel_disparities lanes), and a small modern part with
# more lanes by the LANES parameter. The timing model and the co-simulation (fpga_rtl_test) cover
# both; stereo_benchmark --fpga-only prints the frame rates of both.
parts:
  - {name: xc3s500e, family: xc3se, lanes: 4}
  - {name: xc7a35t, family: xc7, lanes: 16}

# The timing model: the cycles of the RTL core (hw/rtl/stereo_sad_core.v), which runs a band
# as phases one after the other (docs/fpga_core.md): start (register read-in, band checks);
# window + 1 + rows sweeps, each reading one input row of both images from SRAM at a column a
# cycle; per result row ceil(range / parallel_disparities) passes of a column a cycle; per
# result row the write of its result planes, two words a cycle as fast as the SRAM takes them.
# The constants are the RTL's; the co-simulation test checks the model within 2 % of the cycles
# the RTL measures.
timing:
  logic_clock_hz: 50000000     # M6CLK (thesis 2.1)
  sram_clock_hz: 80000000      # MEMCLK, highest stable setting of the first PCB (thesis Table 2-4)
  sram_batch: 12               # requests batched per read/write switch (thesis eq. 2.1, Table 2-2)
  cpu_bus_word_ns: 37          # one 16-bit CPU bus access, four PXA255 memory clocks (thesis 2.4.2)
  start_cycles: 20             # START to the first sweep: register read-in, the band checks (their products a bit a cycle)
  sweep_overhead_cycles: 8     # per sweep beyond a cycle a column: first SRAM answer, the column past the edge
  pass_overhead_cycles: 18     # per pass beyond a cycle a column: shift-register fill, lanes, selector chain, right-view tree
  write_overhead_cycles: 3     # per result row beyond the SRAM's words: pipeline and phase change
  compact_write_overhead_cycles: 8  # per result row of the compact mode beyond a cycle a pixel: the checks' pipeline

# Registers: offsets in 16-bit words from the start of the device region. access: ro (the
# host only reads), rw (the host writes, the device reads), wc (write 1 to act; reads 0).
registers:
  - {name: IDENTITY_MAGIC, offset: 0x00, access: ro, description: "0x5AD5 on this device"}
  - {name: IDENTITY_VERSION, offset: 0x01, access: ro, description: "interface version (device.version)"}
  - name: CAPABILITIES
    offset: 0x02
    access: ro
    description: "what the core computes"
    fields:
      - {name: PREFILTER_NONE, bit: 0, description: "matches grey levels as they are"}
      - {name: PREFILTER_XSOBEL, bit: 1, description: "x-Sobel prefilter clamped to +-PREFILTER_CAP (as StereoBM)"}
      - {name: RIGHT_VIEW, bit: 2, description: "right-view disparity in result word 1"}
      - {name: SECOND_BEST, bit: 3, description: "second best outside best +-1 in result words 0 and 3"}
      - {name: NEIGHBOUR_COSTS, bit: 4, description: "costs at best-1 and best+1 in result words 4 and 5 (RESULT_WORDS 6)"}
      - {name: COST_FLAGS, bit: 7, description: "the minimum-SAD thresholds COST_LOW and COST_HIGH: flags in result word 1"}
      - {name: CAMERA_LEFT, bit: 5, description: "a camera interface for the left camera (registers CAMERA_*); clear: none"}
      - {name: CAMERA_RIGHT, bit: 6, description: "a camera interface for the right camera; stereo capture needs both bits"}
      - {name: COMPACT, bit: 8, description: "the compact mode: RESULT_WORDS 1, one word a pixel with the checks of CHECKS done on the device"}
      - {name: OVERLAP, bit: 9, description: "the board's SRAM controller serves CPU bus reads of the SRAM while the core runs (the core's requests first): the host may read a band's results while the next band runs, into the other result region (not the core's: set by the board)"}
  - {name: LIMIT_MAX_WIDTH, offset: 0x03, access: ro, description: "widest input row, pixels (limits.max_width)"}
  - {name: LIMIT_MAX_RANGE, offset: 0x04, access: ro, description: "most disparities per pixel (limits.max_range)"}
  - {name: LIMIT_WINDOWS, offset: 0x05, access: ro, description: "bit k set: window 2k+1 supported"}
  - {name: LIMIT_PARALLEL, offset: 0x06, access: ro, description: "disparities costed per logic cycle"}
  - name: CONTROL
    offset: 0x08
    access: wc
    description: "commands; the device clears RESET and START when it has taken them"
    fields:
      - {name: RESET, bit: 0, description: "abort any run, clear STATUS and the interrupt"}
      - {name: START, bit: 1, description: "run one band with the registers below"}
      - {name: IRQ_ENABLE, bit: 2, description: "raise the interrupt when a run ends (kept while set)"}
      - {name: IRQ_ACK, bit: 3, description: "clear IRQ_PENDING"}
  - name: STATUS
    offset: 0x09
    access: ro
    description: "state of the core"
    fields:
      - {name: BUSY, bit: 0, description: "a run is in progress"}
      - {name: DONE, bit: 1, description: "the last run finished; results, RESULT_FRAME_ID, RESULT_CHECKSUM and INPUT_CHECKSUM_* valid"}
      - {name: ERROR, bit: 2, description: "the last run was refused or failed; ERROR_CODE says why"}
      - {name: IRQ_PENDING, bit: 3, description: "a run ended and IRQ_ENABLE was set; cleared by IRQ_ACK"}
      - {name: ERROR_CODE, bit: 8, width: 8, description: "see error_codes"}
  - {name: FRAME_ID, offset: 0x0A, access: rw, description: "the host's tag of the run"}
  - {name: RESULT_FRAME_ID, offset: 0x0B, access: ro, description: "FRAME_ID of the run the results belong to"}
  - {name: WIDTH, offset: 0x0C, access: rw, description: "pixels per input row"}
  - {name: HEIGHT, offset: 0x0D, access: rw, description: "input rows of the band"}
  - {name: STRIDE, offset: 0x0E, access: rw, description: "words between input rows (two 8-bit pixels a word)"}
  - {name: WINDOW, offset: 0x0F, access: rw, description: "side of the SAD window, odd"}
  - {name: MIN_DISPARITY, offset: 0x10, access: rw, description: "smallest disparity searched, signed 16 bits"}
  - {name: RANGE, offset: 0x11, access: rw, description: "disparities searched"}
  - {name: PREFILTER, offset: 0x12, access: rw, description: "0 none, 1 x-Sobel"}
  - {name: PREFILTER_CAP, offset: 0x13, access: rw, description: "clamp of the x-Sobel response, 1..63"}
  - {name: OUTPUT_FIRST_ROW, offset: 0x14, access: rw, description: "first band row with results; the window (and the prefilter's row above and below) must stay inside the band: the prefilter repeats the band's first and last rows, which is right only at the image's own edges"}
  - {name: OUTPUT_ROWS, offset: 0x15, access: rw, description: "band rows with results"}
  - {name: RESULT_WORDS, offset: 0x16, access: rw, description: "result words a pixel: 6, or 4 without the neighbour costs (words 4 and 5; the host needs them for subpixel refinement only), or 1: the compact word (memory.compact_word; CAPABILITIES.COMPACT)"}
  - {name: LEFT_BASE_LO, offset: 0x18, access: rw, description: "SRAM word address of the left band, bits 0-15"}
  - {name: LEFT_BASE_HI, offset: 0x19, access: rw, description: "bits 16-18"}
  - {name: RIGHT_BASE_LO, offset: 0x1A, access: rw, description: "SRAM word address of the right band, bits 0-15"}
  - {name: RIGHT_BASE_HI, offset: 0x1B, access: rw, description: "bits 16-18"}
  - {name: RESULT_BASE_LO, offset: 0x1C, access: rw, description: "SRAM word address of the results, bits 0-15"}
  - {name: RESULT_BASE_HI, offset: 0x1D, access: rw, description: "bits 16-18"}
  - {name: RESULT_CHECKSUM_LO, offset: 0x20, access: ro, description: "Fletcher-32 of the result words of the run, bits 0-15"}
  - {name: RESULT_CHECKSUM_HI, offset: 0x21, access: ro, description: "bits 16-31"}
  - {name: CYCLES_LO, offset: 0x22, access: ro, description: "logic clock cycles of the last run (timing model), bits 0-15"}
  - {name: CYCLES_HI, offset: 0x23, access: ro, description: "bits 16-31"}
  - {name: RUNS_DONE, offset: 0x24, access: ro, description: "runs finished since power-up (wraps)"}
  - {name: RUNS_FAILED, offset: 0x25, access: ro, description: "runs ended with ERROR since power-up (wraps)"}
  - {name: RESETS, offset: 0x26, access: ro, description: "RESET commands taken since power-up (wraps)"}
  - {name: SCRATCH, offset: 0x27, access: rw, description: "free for the host (tests)"}
  - {name: COST_LOW, offset: 0x28, access: rw, description: "minimum-SAD threshold (thesis 6.5.2): result word 1's BELOW_LOW flags a best SAD below it (0: never)"}
  - {name: COST_HIGH, offset: 0x29, access: rw, description: "minimum-SAD threshold: ABOVE_HIGH flags a best SAD above it (0xFFFF: never)"}
  - {name: INPUT_CHECKSUM_LEFT_LO, offset: 0x2A, access: ro, description: "Fletcher-32 of the left input words the sweeps of the run read, in the order read (each sweep's source row, band row OUTPUT_FIRST_ROW - WINDOW/2 - 1 + k clamped to the band, words 0 .. ceil(WIDTH/2) - 1), bits 0-15: the host compares it with what it uploaded"}
  - {name: INPUT_CHECKSUM_LEFT_HI, offset: 0x2B, access: ro, description: "bits 16-31"}
  - {name: INPUT_CHECKSUM_RIGHT_LO, offset: 0x2C, access: ro, description: "the same of the right input words, bits 0-15"}
  - {name: INPUT_CHECKSUM_RIGHT_HI, offset: 0x2D, access: ro, description: "bits 16-31"}
  - name: CHECKS
    offset: 0x2E
    access: rw
    description: "what the compact mode (RESULT_WORDS 1) does to each pixel before its word is written; ignored otherwise"
    fields:
      - {name: LEFT_RIGHT, bit: 0, description: "invalid unless the right view at x - d exists and is within LR_MAX_DIFF of d"}
      - {name: UNIQUENESS, bit: 1, description: "invalid if a second best exists and SECOND_COST x 4096 < BEST_COST x (4096 + UNIQUENESS_RATIO)"}
      - {name: COST_THRESHOLDS, bit: 2, description: "invalid if the best cost is below COST_LOW or above COST_HIGH"}
      - {name: SUBPIXEL, bit: 4, width: 2, description: "0 integer disparities, 1 equiangular, 2 parabola: the CPU backend's refineSubpixel() in integers"}
  - {name: LR_MAX_DIFF, offset: 0x2F, access: rw, description: "the left-right check's tolerance, pixels (0..255)"}
  - {name: UNIQUENESS_RATIO, offset: 0x30, access: rw, description: "the uniqueness ratio in steps of 1/4096 (0..40960: ratios 0..10)"}

  # The camera interfaces (thesis 2.6: both cameras wired to the FPGA, which listens to their
  # PCLK, HSYNC, VSYNC and Y0-Y7): a block of its own beside the core. It writes each pair of
  # frames into a buffer in SRAM, two pixels a word as the core's input bands, each frame
  # followed by its line checksums (camera.line_checksum_words), and latches the cycle counter
  # at each view's first pixel. The core may match a held pair where it lies: a band's
  # LEFT_BASE and RIGHT_BASE may point into the frame buffers (its results may not). Present when CAPABILITIES.CAMERA_LEFT and
  # CAMERA_RIGHT are set; a device without it reads 0 there.
  - name: CAMERA_CONTROL
    offset: 0x40
    access: wc
    description: "camera commands; the device clears every bit but IRQ_ENABLE when it has taken them"
    fields:
      - {name: STOP, bit: 0, description: "stop capturing now (a pair being written is abandoned), clear ERROR"}
      - {name: START, bit: 1, description: "capture pairs from the next frame start on, into the free buffers"}
      - {name: SINGLE, bit: 2, description: "capture the next pair only, then stop"}
      - {name: IRQ_ENABLE, bit: 3, description: "raise the camera interrupt when a pair is complete or capture fails (kept while set)"}
      - {name: RELEASE_0, bit: 4, description: "the host is done with buffer 0: clear READY_0, the buffer may be written again"}
      - {name: RELEASE_1, bit: 5, description: "the same for buffer 1"}
      - {name: LATCH_CLOCK, bit: 6, description: "copy the cycle counter into CAMERA_CLOCK"}
  - name: CAMERA_STATUS
    offset: 0x41
    access: ro
    description: "state of the camera interfaces"
    fields:
      - {name: RUNNING, bit: 0, description: "capturing (START, or SINGLE until its pair is complete)"}
      - {name: READY_0, bit: 1, description: "buffer 0 holds a complete pair the host has not released"}
      - {name: READY_1, bit: 2, description: "buffer 1 holds a complete pair the host has not released"}
      - {name: ERROR, bit: 3, description: "capture stopped on an error; ERROR_CODE says why (cleared by STOP)"}
      - {name: NEWEST, bit: 4, description: "the buffer of the newest complete pair"}
      - {name: ERROR_CODE, bit: 8, width: 8, description: "see error_codes"}
  - {name: CAMERA_WIDTH, offset: 0x42, access: rw, description: "pixels per line of both cameras (camera.min_width .. LIMIT_CAMERA_MAX_WIDTH)"}
  - {name: CAMERA_HEIGHT, offset: 0x43, access: rw, description: "lines per frame of both cameras (camera.min_height .. LIMIT_CAMERA_MAX_HEIGHT)"}
  - {name: CAMERA_FORMAT, offset: 0x44, access: rw, description: "pixel format: 0 grey (Y0-Y7, the cameras in 8-bit mode; UV is not wired)"}
  - {name: CAMERA_BUFFERS, offset: 0x45, access: rw, description: "pairs of frame buffers, 1 or 2 (2: the host reads one pair while the next is written); 0: none, the whole SRAM is the core's"}
  - {name: CAMERA_BASE_LO, offset: 0x46, access: rw, description: "SRAM word address of the frame buffers, bits 0-15: view v (0 left, 1 right) of buffer b at CAMERA_BASE + (2b + v) x frame words"}
  - {name: CAMERA_BASE_HI, offset: 0x47, access: rw, description: "bits 16-18"}
  - {name: LIMIT_CAMERA_MAX_WIDTH, offset: 0x48, access: ro, description: "widest camera line, pixels (camera.max_width)"}
  - {name: LIMIT_CAMERA_MAX_HEIGHT, offset: 0x49, access: ro, description: "most camera lines (camera.max_height)"}
  - {name: CAMERA_FRAME_COUNT, offset: 0x4A, access: ro, description: "pairs written into a buffer since power-up (wraps)"}
  - {name: CAMERA_PAIRS_DROPPED, offset: 0x4B, access: ro, description: "pairs not written because the host held every buffer, since power-up (wraps)"}
  - {name: CAMERA_ERRORS, offset: 0x4C, access: ro, description: "captures ended with ERROR since power-up (wraps)"}
  - {name: CAMERA_CLOCK_LO, offset: 0x4E, access: ro, description: "the cycle counter (logic clock, free-running from power-up) at the last LATCH_CLOCK, bits 0-15"}
  - {name: CAMERA_CLOCK_HI, offset: 0x4F, access: ro, description: "bits 16-31"}
  - {name: CAMERA_SEQUENCE_0, offset: 0x50, access: ro, description: "CAMERA_FRAME_COUNT of the pair in buffer 0 (its number, from 0)"}
  - {name: CAMERA_SEQUENCE_1, offset: 0x51, access: ro, description: "the same for buffer 1"}
  - {name: CAMERA_LEFT_STAMP_0_LO, offset: 0x52, access: ro, description: "cycle counter at the first pixel of buffer 0's left frame, bits 0-15"}
  - {name: CAMERA_LEFT_STAMP_0_HI, offset: 0x53, access: ro, description: "bits 16-31"}
  - {name: CAMERA_RIGHT_STAMP_0_LO, offset: 0x54, access: ro, description: "cycle counter at the first pixel of buffer 0's right frame, bits 0-15"}
  - {name: CAMERA_RIGHT_STAMP_0_HI, offset: 0x55, access: ro, description: "bits 16-31"}
  - {name: CAMERA_LEFT_STAMP_1_LO, offset: 0x56, access: ro, description: "the same for buffer 1's left frame, bits 0-15"}
  - {name: CAMERA_LEFT_STAMP_1_HI, offset: 0x57, access: ro, description: "bits 16-31"}
  - {name: CAMERA_RIGHT_STAMP_1_LO, offset: 0x58, access: ro, description: "the same for buffer 1's right frame, bits 0-15"}
  - {name: CAMERA_RIGHT_STAMP_1_HI, offset: 0x59, access: ro, description: "bits 16-31"}

error_codes:
  - {name: NONE, value: 0, description: "no error"}
  - {name: BAD_GEOMETRY, value: 1, description: "WIDTH, HEIGHT, STRIDE or the output rows out of range (camera: CAMERA_WIDTH or CAMERA_HEIGHT, CAMERA_BUFFERS)"}
  - {name: BAD_WINDOW, value: 2, description: "WINDOW not an odd size the core has"}
  - {name: BAD_RANGE, value: 3, description: "RANGE or MIN_DISPARITY out of range"}
  - {name: BAD_PREFILTER, value: 4, description: "PREFILTER or PREFILTER_CAP not supported"}
  - {name: BAD_MEMORY, value: 5, description: "a buffer leaves the SRAM or buffers overlap (the core's results and the camera's frame buffers while CAMERA_BUFFERS > 0 included; the core's input bands may lie in a frame buffer)"}
  - {name: BAD_RESULT_WORDS, value: 6, description: "RESULT_WORDS neither 4 nor 6"}
  - {name: NO_CAMERA, value: 7, description: "camera: the device has no camera interfaces"}
  - {name: BAD_CAMERA_FORMAT, value: 8, description: "camera: CAMERA_FORMAT not a format the interfaces have"}
  - {name: SIGNAL_LOST, value: 9, description: "camera: no frame start from a camera for camera.signal_timeout_cycles"}
  - {name: FRAME_SIZE, value: 10, description: "camera: a camera delivered a frame of another size than CAMERA_WIDTH x CAMERA_HEIGHT"}
  - {name: BAD_CHECKS, value: 11, description: "CHECKS, LR_MAX_DIFF or UNIQUENESS_RATIO out of range in the compact mode"}

# The band in SRAM and the results, per output pixel. Each result row is RESULT_WORDS planes
# of WIDTH words, one per result word: word k of pixel x in result row j is at
# RESULT_BASE + (j * RESULT_WORDS + k) * WIDTH + x. The host reads a row as one run in address
# order (each word once, through the checksum) and converts each plane with vector
# instructions while the row is in its cache.
memory:
  pixels_per_word: 2           # input pixels: bits 0-7 the even column, bits 8-15 the odd one
  result_words_per_pixel: 6    # planes of WIDTH words in each result row (RESULT_WORDS 6)
  result_words_without_neighbour_costs: 4  # RESULT_WORDS 4: words 0-3 only
  no_cost: 0xFFFF              # a cost word that holds no candidate
  # RESULT_WORDS 1: one word a pixel, the disparity in 1/16 pixel (the CPU backend's
  # kSubpixelScale) as a signed 16-bit number, or invalid_disparity where the pixel has no
  # candidate or fails a check of CHECKS. One plane of WIDTH words a result row.
  compact_word:
    subpixel_scale: 16
    invalid_disparity: 0x8000
    uniqueness_one: 4096
  result_words:
    - name: INDICES
      word: 0
      fields:
        - {name: BEST_INDEX, bit: 0, width: 8, description: "1 + (best disparity - MIN_DISPARITY); 0: no candidate"}
        - {name: SECOND_INDEX, bit: 8, width: 8, description: "1 + (second best outside best +-1 - MIN_DISPARITY); 0: none"}
    - name: RIGHT
      word: 1
      fields:
        - {name: RIGHT_INDEX, bit: 0, width: 8, description: "1 + (right-view disparity at right column x - MIN_DISPARITY); 0: none"}
        - {name: BELOW_LOW, bit: 8, description: "pixel x's best SAD is below COST_LOW (0 without a best)"}
        - {name: ABOVE_HIGH, bit: 9, description: "pixel x's best SAD is above COST_HIGH (0 without a best)"}
    - {name: BEST_COST, word: 2, description: "SAD of the best match (no_cost: none)"}
    - {name: SECOND_COST, word: 3, description: "SAD of the second best outside best +-1"}
    - {name: COST_MINUS, word: 4, description: "SAD at best - 1 (no_cost: not searched or no candidate); RESULT_WORDS 6 only"}
    - {name: COST_PLUS, word: 5, description: "SAD at best + 1; RESULT_WORDS 6 only"}

# The camera interfaces (registers CAMERA_*): what they take, and how the device model's
# cameras (COMedia C3038, OmniVision OV6630, thesis 2.6) deliver.
camera:
  min_width: 16
  max_width: 640            # a line FIFO of one block RAM per camera (320 words)
  min_height: 16
  max_height: 480
  max_buffers: 2            # double buffering: the host reads one pair while the next is written
  pixel_formats: [grey]     # CAMERA_FORMAT 0; Y0-Y7 only are wired (thesis Table 2-5)
  pixel_clock_hz: 18000000  # PCLK of the cameras in 8-bit mode (about 18 MHz, thesis 2.6)
  # After its (width + 1) / 2 * height pixel words each frame holds a Fletcher-32 (as the
  # core's checksums) of each of its lines, in line order, as two words (bits 0-15, 16-31),
  # written as the line goes into SRAM: what the host expects the core's INPUT_CHECKSUM_* of a
  # band matched in the frame buffer to be, without reading the pixels.
  line_checksum_words: 2
  signal_timeout_cycles: 67108864  # 2^26 logic cycles (1.34 s) without a frame start: SIGNAL_LOST
  # Frame sizes the documentation's SRAM budget lists (what fits the SRAM, single and double buffered).
  budget_sizes: [[640, 480], [352, 288], [320, 240], [640, 407]]
