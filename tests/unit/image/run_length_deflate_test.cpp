#include "renderer/image/run_length_deflate.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace glint {
namespace {

using image_io_detail::run_length_deflate;

// zlib's inflate of raw deflate data (no header), which checks every code and block; empty on any error.
std::vector<unsigned char> inflate_raw(const std::vector<unsigned char>& stream, std::size_t expected_size,
                                       int& status) {
  z_stream z{};
  EXPECT_EQ(inflateInit2(&z, -15), Z_OK);
  std::vector<unsigned char> out(expected_size + 64);
  z.next_in = const_cast<unsigned char*>(stream.data());
  z.avail_in = static_cast<uInt>(stream.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  status = inflate(&z, Z_FINISH);
  out.erase(out.end() - static_cast<std::ptrdiff_t>(z.avail_out), out.end());  // shrinks only: never fills
  const bool used_all = z.avail_in == 0;
  inflateEnd(&z);
  if (!used_all) status = Z_DATA_ERROR;
  return out;
}

void expect_round_trip(const std::vector<unsigned char>& data, const std::string& what) {
  std::vector<unsigned char> stream;
  run_length_deflate(data.data(), data.size(), true, stream);
  int status = 0;
  const std::vector<unsigned char> back = inflate_raw(stream, data.size(), status);
  EXPECT_EQ(status, Z_STREAM_END) << what;
  EXPECT_TRUE(back == data) << what << ": " << back.size() << " bytes back of " << data.size();
}

std::vector<unsigned char> random_bytes(std::size_t size, int distinct, std::uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> byte(0, distinct - 1);
  std::vector<unsigned char> data(size);
  for (unsigned char& b : data) b = static_cast<unsigned char>(byte(random));
  return data;
}

// docs/dev/architecture.md, "Run-length deflate": zlib inflates what it makes back to the same bytes, for the inputs
// where an encoder goes wrong: nothing, one byte, one value throughout (runs of 258 and the rest, across the
// block boundary at 256 KiB), every byte value once, noise over few and over all values, runs of every length
// 1 to 300 between other bytes, and a frame-like mix of long runs and noise over several blocks.
TEST(RunLengthDeflate, ZlibInflatesItBackToTheSameBytes) {
  expect_round_trip({}, "empty");
  expect_round_trip({42}, "one byte");
  expect_round_trip({7, 7}, "two equal bytes");
  expect_round_trip({7, 7, 7, 7}, "one byte and a run of three");
  expect_round_trip(std::vector<unsigned char>(1000, 0), "zeros");
  expect_round_trip(std::vector<unsigned char>((std::size_t{1} << 18) + 777, 200), "one value over two blocks");
  std::vector<unsigned char> every_value(256);
  for (int i = 0; i < 256; ++i) every_value[static_cast<std::size_t>(i)] = static_cast<unsigned char>(i);
  expect_round_trip(every_value, "every byte once");
  expect_round_trip(random_bytes(100000, 3, 1), "noise over three values");
  expect_round_trip(random_bytes(100000, 256, 2), "noise over all values");
  std::vector<unsigned char> runs;
  for (int length = 1; length <= 300; ++length) {
    runs.insert(runs.end(), static_cast<std::size_t>(length), static_cast<unsigned char>(length));
    runs.push_back(static_cast<unsigned char>(length + 1));
  }
  expect_round_trip(runs, "runs of 1 to 300");
  std::mt19937 random(3);
  std::vector<unsigned char> frame;
  while (frame.size() < 900000) {
    const bool flat = random() % 2 == 0;
    const std::size_t length = 1 + random() % 5000;
    for (std::size_t i = 0; i < length; ++i)
      frame.push_back(flat ? static_cast<unsigned char>(0)
                           : static_cast<unsigned char>(random() % 5 == 0 ? 255 : random() % 3));
  }
  expect_round_trip(frame, "a frame's mix over four blocks");
  // Byte k Fibonacci(k) times, shuffled: Huffman's own code would be 25 bits deep, past deflate's 15.
  std::vector<unsigned char> skewed;
  std::uint64_t previous = 1, current = 1;
  for (int k = 0; k < 26; ++k) {
    skewed.insert(skewed.end(), static_cast<std::size_t>(current), static_cast<unsigned char>(k * 9));
    const std::uint64_t next = previous + current;
    previous = current;
    current = next;
  }
  std::shuffle(skewed.begin(), skewed.end(), std::mt19937(7));
  expect_round_trip(skewed, "Fibonacci frequencies");
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    std::mt19937 sizes(seed);
    std::vector<unsigned char> data = random_bytes(sizes() % 5000, 1 + static_cast<int>(sizes() % 20), seed);
    for (std::size_t i = 1; i < data.size(); ++i)
      if (sizes() % 4 == 0) data[i] = data[i - 1];  // runs of every length
    expect_round_trip(data, fmt::format("random input {}", seed));
  }
}

// Streams made apart without `final` end on a byte boundary with an empty stored block, so that laid end to end
// (the PNG writer's segments) they are one stream; each starts with no history, so a run never reaches back into
// the segment before.
TEST(RunLengthDeflate, SegmentsLaidEndToEndAreOneStream) {
  std::vector<unsigned char> whole;
  std::vector<unsigned char> stream;
  for (int segment = 0; segment < 5; ++segment) {
    // Each segment starts with the byte the one before ended on: a run across the seam must not be made.
    std::vector<unsigned char> data =
        random_bytes(30000 + static_cast<std::size_t>(segment) * 7, 4, 10u + static_cast<std::uint32_t>(segment));
    data.insert(data.begin(), 100, static_cast<unsigned char>(9));
    data.insert(data.end(), 100, static_cast<unsigned char>(9));
    const bool final = segment == 4;
    const std::size_t before = stream.size();
    run_length_deflate(data.data(), data.size(), final, stream);
    if (!final) {
      ASSERT_GE(stream.size() - before, 4U);
      EXPECT_EQ(std::vector<unsigned char>(stream.end() - 4, stream.end()),
                (std::vector<unsigned char>{0, 0, 0xff, 0xff}))
          << "segment " << segment << " ends on an empty stored block";
    }
    whole.insert(whole.end(), data.begin(), data.end());
  }
  int status = 0;
  EXPECT_TRUE(inflate_raw(stream, whole.size(), status) == whole);
  EXPECT_EQ(status, Z_STREAM_END);
}

std::size_t zlib_run_length_size(const std::vector<unsigned char>& data) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE), Z_OK);
  std::vector<unsigned char> out(deflateBound(&z, static_cast<uLong>(data.size())) + 16);
  z.next_in = const_cast<unsigned char*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  const std::size_t size = out.size() - z.avail_out;
  deflateEnd(&z);
  return size;
}

// It compresses as zlib's own Z_RLE strategy does, the same kind of stream: within 2 % of zlib's size on noise
// over few values (where the Huffman codes are all there is) and on a frame-like mix; and a flat run costs a few
// bits per 258 bytes.
TEST(RunLengthDeflate, CompressesAsZlibsRunLengthStrategy) {
  std::vector<unsigned char> stream;
  run_length_deflate(std::vector<unsigned char>(258000, 5).data(), 258000, true, stream);
  EXPECT_LT(stream.size(), 1000U);
  std::mt19937 random(5);
  std::vector<unsigned char> frame;
  while (frame.size() < 600000) {
    const bool flat = random() % 2 == 0;
    const std::size_t length = 1 + random() % 3000;
    for (std::size_t i = 0; i < length; ++i)
      frame.push_back(flat ? static_cast<unsigned char>(0)
                           : static_cast<unsigned char>(random() % 5 == 0 ? 255 : random() % 3));
  }
  for (const auto& [what, data] :
       {std::pair{"noise over three values", random_bytes(300000, 3, 4)},
        std::pair{"noise over 40 values", random_bytes(300000, 40, 6)}, std::pair{"a frame's mix", frame}}) {
    stream.clear();
    run_length_deflate(data.data(), data.size(), true, stream);
    const std::size_t zlib_size = zlib_run_length_size(data);
    EXPECT_LT(static_cast<double>(stream.size()), 1.02 * static_cast<double>(zlib_size))
        << fmt::format("{}: {} bytes against zlib's {}", what, stream.size(), zlib_size);
  }
}

}  // namespace
}  // namespace glint
