// libFuzzer target: tridem::fuzz::read_run_file (fuzz_readers.cpp says what the CLI reads there).
#include "fuzz_input.hpp"
#include "fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const tridem::fuzz::Reader reader{"run_file", tridem::fuzz::read_run_file, ".h5"};
  static tridem::fuzz::InputFile input(reader.name, reader.extension);
  (void)tridem::fuzz::read_or_refuse(reader, input.write(data, size));
  return 0;
}
