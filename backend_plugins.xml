<library path="lib/libembedded_stereo_backend_plugins">
  <class name="embedded_stereo/cpu" type="embedded_stereo::CpuBackend"
         base_class_type="embedded_stereo::StereoBackend">
    <description>
      SAD block matching on the CPU (running sums, SIMD, multi-threaded): the software
      fallback and the reference other backends must match bit for bit.
    </description>
  </class>
</library>
