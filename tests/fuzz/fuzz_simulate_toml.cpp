// libFuzzer target: tridem::fuzz::read_simulate_toml (fuzz_readers.hpp says what the CLI reads
// there).
#include "fuzz_input.hpp"
#include "fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tridem::fuzz::InputFile input("simulate_toml", ".toml");
  const std::filesystem::path& path = input.write(data, size);
  tridem::fuzz::refused_or_read([&] { tridem::fuzz::read_simulate_toml(path); });
  return 0;
}
