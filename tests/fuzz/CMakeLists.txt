# libFuzzer harnesses, one executable per reader (clang only: configure with
# CC=clang-14 CXX=clang++-14 -DHEADWAY_FUZZ=ON; scripts/fuzz.sh does).
set(HEADWAY_FUZZ_READERS tum imagelist g2o carmen lasertxt features matches mapyaml pgm image
    pcd camera obstacles config)
foreach(reader ${HEADWAY_FUZZ_READERS})
  add_executable(fuzz_${reader} readers.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE HEADWAY_FUZZ_READER="${reader}")
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${reader} PRIVATE headway::io headway_settings)
  # The in-memory decoders' private headers (png_direct.hpp, pcd_direct.hpp).
  target_include_directories(fuzz_${reader} PRIVATE ${PROJECT_SOURCE_DIR}/lib/io/src)
endforeach()
