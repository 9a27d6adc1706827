<library path="lib/libembedded_stereo_backend_plugins">
  <class name="embedded_stereo/cpu" type="embedded_stereo::CpuBackend"
         base_class_type="embedded_stereo::StereoBackend">
    <description>
      SAD block matching on the CPU (running sums, SIMD, multi-threaded): the software
      fallback and the reference other backends must match bit for bit.
    </description>
  </class>
  <class name="embedded_stereo/fpga" type="embedded_stereo::FpgaBackend"
         base_class_type="embedded_stereo::StereoBackend">
    <description>
      SAD matching offloaded to the FPGA device of hw/registers.yaml (a board on uio:, the
      fpga_emulator process on shm:, or the device model in-process), bit-exact with
      embedded_stereo/cpu, which takes over any frame the device fails.
    </description>
  </class>
</library>
