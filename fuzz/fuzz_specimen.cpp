// libFuzzer target: any bytes given to the specimen reader are either a specimen or refused with an
// InputError. Each input is read twice: as it is (the header and checksum checks), and with its size
// field and checksum made to fit (so that mutations reach the structure reader behind them).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "core/binary_archive.hpp"
#include "io/specimen_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        (void)crushlab::parse_specimen(bytes, "fuzz.clb");
    } catch (const crushlab::InputError&) {
    }
    if (bytes.size() >= 32) {
        const std::uint64_t payload = bytes.size() - 32;
        std::memcpy(bytes.data() + 16, &payload, 8);
        const std::uint64_t sum = crushlab::fnv1a(bytes.data(), bytes.size() - 8);
        std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
        try {
            (void)crushlab::parse_specimen(bytes, "fuzz.clb");
        } catch (const crushlab::InputError&) {
        }
    }
    return 0;
}
