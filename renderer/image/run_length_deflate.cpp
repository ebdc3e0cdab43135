// Run-length deflate (docs/dev/architecture.md, "Run-length deflate"): each block's bytes become literals and runs of
// the byte before (length 3 to 258 at distance 1), counted as they are found, then coded with Huffman codes made
// for that block (RFC 1951 section 3.2.7). zlib's Z_RLE strategy makes the same kind of stream; this one skips
// zlib's general machinery (a hash table it never uses for runs, a block decision per token), which is half its
// time on a render's filtered rows.
#include "renderer/image/run_length_deflate.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace glint::image_io_detail {
namespace {

constexpr int literal_length_symbols = 286;  // 0-255 literals, 256 end of block, 257-285 lengths
constexpr int end_of_block = 256;
constexpr int code_length_symbols = 19;
constexpr int longest_code = 15;
constexpr int longest_code_length_code = 7;
constexpr std::size_t shortest_run = 3;
constexpr std::size_t longest_run = 258;
// Input bytes a block at most: each block has its own codes, which follow the image's statistics down the frame;
// a block's code tables cost ~100 bytes.
constexpr std::size_t block_bytes = std::size_t{1} << 18;
constexpr std::uint32_t run_token = 0x10000;  // a token at or above is a run of (token - run_token) bytes

// Least significant bit first, as deflate packs everything but the Huffman codes (which canonical_codes
// reverses), into a buffer sized in advance.
class BitWriter {
 public:
  explicit BitWriter(unsigned char* at) : at_(at) {}
  void put(std::uint32_t value, int bit_count) {
    bits_ |= static_cast<std::uint64_t>(value) << count_;
    count_ += bit_count;
    if (count_ >= 32) {
      const auto word = static_cast<std::uint32_t>(bits_);
      std::memcpy(at_, &word, sizeof word);  // little-endian: x86-64 and every target glint builds for
      at_ += sizeof word;
      bits_ >>= 32;
      count_ -= 32;
    }
  }
  // Pads with zero bits to the next byte boundary.
  void align() {
    for (; count_ > 0; count_ -= 8) {
      *at_++ = static_cast<unsigned char>(bits_);
      bits_ >>= 8;
    }
    bits_ = 0;
    count_ = 0;
  }
  void bytes(const unsigned char* data, std::size_t size) {
    std::memcpy(at_, data, size);
    at_ += size;
  }
  unsigned char* end() const { return at_; }

 private:
  unsigned char* at_;
  std::uint64_t bits_ = 0;
  int count_ = 0;
};

// Huffman code lengths of at most `limit` bits for the symbols of nonzero `frequency`: Huffman's lengths from the
// two-queue method over the sorted weights, then the longest cut to `limit` and the code made whole again by
// lengthening shorter codes, most frequent symbols shortest (the method of miniz's tdefl). One symbol alone gets
// length 1.
void huffman_lengths(const std::uint32_t* frequency, int symbols, int limit, std::uint8_t* lengths) {
  std::fill(lengths, lengths + symbols, std::uint8_t{0});
  std::vector<int> used;
  for (int s = 0; s < symbols; ++s)
    if (frequency[s] != 0) used.push_back(s);
  if (used.empty()) return;
  if (used.size() == 1) {
    lengths[used[0]] = 1;
    return;
  }
  std::sort(used.begin(), used.end(),
            [frequency](int a, int b) { return frequency[a] != frequency[b] ? frequency[a] < frequency[b] : a < b; });
  const auto leaves = static_cast<int>(used.size());
  std::vector<std::uint64_t> weight(static_cast<std::size_t>(2 * leaves));
  std::vector<int> parent(static_cast<std::size_t>(2 * leaves), -1);
  for (int i = 0; i < leaves; ++i) weight[static_cast<std::size_t>(i)] = frequency[used[static_cast<std::size_t>(i)]];
  int next_leaf = 0;
  int next_inner = leaves;
  int made = leaves;
  const auto lightest = [&] {
    if (next_leaf < leaves && (next_inner >= made || weight[static_cast<std::size_t>(next_leaf)] <=
                                                         weight[static_cast<std::size_t>(next_inner)]))
      return next_leaf++;
    return next_inner++;
  };
  for (int k = 0; k < leaves - 1; ++k) {
    const int a = lightest();
    const int b = lightest();
    weight[static_cast<std::size_t>(made)] = weight[static_cast<std::size_t>(a)] + weight[static_cast<std::size_t>(b)];
    parent[static_cast<std::size_t>(a)] = made;
    parent[static_cast<std::size_t>(b)] = made;
    ++made;
  }
  std::vector<int> depth(static_cast<std::size_t>(made), 0);  // a node's parent comes after it
  for (int i = made - 2; i >= 0; --i)
    depth[static_cast<std::size_t>(i)] = depth[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])] + 1;

  std::array<int, 64> at_length{};
  for (int i = 0; i < leaves; ++i)
    ++at_length[static_cast<std::size_t>(std::min(depth[static_cast<std::size_t>(i)], limit))];
  // Kraft's sum in units of 2^-limit; cutting lengths to `limit` may have made it more than whole.
  std::uint64_t kraft = 0;
  for (int length = 1; length <= limit; ++length)
    kraft += static_cast<std::uint64_t>(at_length[static_cast<std::size_t>(length)]) << (limit - length);
  while (kraft > (std::uint64_t{1} << limit)) {
    // One code at the limit goes, and a shorter code splits into two one longer: one unit less.
    --at_length[static_cast<std::size_t>(limit)];
    for (int length = limit - 1; length > 0; --length) {
      if (at_length[static_cast<std::size_t>(length)] != 0) {
        --at_length[static_cast<std::size_t>(length)];
        at_length[static_cast<std::size_t>(length) + 1] += 2;
        break;
      }
    }
    --kraft;
  }
  int symbol = leaves - 1;  // the most frequent
  for (int length = 1; length <= limit; ++length)
    for (int k = 0; k < at_length[static_cast<std::size_t>(length)]; ++k)
      lengths[used[static_cast<std::size_t>(symbol--)]] = static_cast<std::uint8_t>(length);
}

// The canonical codes of RFC 1951 section 3.2.2 for `lengths`, bit-reversed for the least-significant-first writer.
void canonical_codes(const std::uint8_t* lengths, int symbols, std::uint16_t* codes) {
  std::array<int, longest_code + 1> at_length{};
  for (int s = 0; s < symbols; ++s) ++at_length[lengths[s]];
  at_length[0] = 0;
  std::array<int, longest_code + 1> next{};
  int code = 0;
  for (int length = 1; length <= longest_code; ++length) {
    code = (code + at_length[static_cast<std::size_t>(length - 1)]) << 1;
    next[static_cast<std::size_t>(length)] = code;
  }
  for (int s = 0; s < symbols; ++s) {
    const int length = lengths[s];
    if (length == 0) continue;
    int forward = next[static_cast<std::size_t>(length)]++;
    int reversed = 0;
    for (int bit = 0; bit < length; ++bit, forward >>= 1) reversed = (reversed << 1) | (forward & 1);
    codes[s] = static_cast<std::uint16_t>(reversed);
  }
}

struct LengthCode {
  std::uint16_t symbol = 0;
  std::uint8_t extra_bits = 0;
  std::uint16_t extra = 0;
};

// Run length 3-258 -> its length symbol and extra bits (RFC 1951 section 3.2.5).
const std::array<LengthCode, longest_run + 1>& length_codes() {
  static const std::array<LengthCode, longest_run + 1> table = [] {
    constexpr std::array<int, 29> base = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                          31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    constexpr std::array<int, 29> extra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                           2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    std::array<LengthCode, longest_run + 1> made{};
    for (int length = 3; length <= 258; ++length) {
      std::size_t code = 28;
      while (base[code] > length) --code;
      made[static_cast<std::size_t>(length)] = {static_cast<std::uint16_t>(257 + code),
                                                static_cast<std::uint8_t>(extra[code]),
                                                static_cast<std::uint16_t>(length - base[code])};
    }
    return made;
  }();
  return table;
}

// One dynamic block of data[first, last); data[first - 1], when first > 0, is the history a run may start from.
void write_block(const unsigned char* data, std::size_t first, std::size_t last, bool final, BitWriter& out,
                 std::vector<std::uint32_t>& tokens) {
  const auto& lengths_of = length_codes();
  std::array<std::uint32_t, literal_length_symbols> frequency{};
  tokens.clear();
  std::size_t i = first;
  if (i == 0 && i < last) {
    tokens.push_back(data[0]);
    ++frequency[data[0]];
    ++i;
  }
  while (i < last) {
    const unsigned char previous = data[i - 1];
    if (data[i] != previous) {
      tokens.push_back(data[i]);
      ++frequency[data[i]];
      ++i;
      continue;
    }
    const std::size_t most = std::min(longest_run, last - i);
    std::size_t run = 1;
    while (run < most && data[i + run] == previous) ++run;
    if (run >= shortest_run) {
      tokens.push_back(run_token + static_cast<std::uint32_t>(run));
      ++frequency[lengths_of[run].symbol];
      i += run;
    } else {
      tokens.push_back(data[i]);
      ++frequency[data[i]];
      ++i;
    }
  }
  frequency[end_of_block] = 1;

  std::array<std::uint8_t, literal_length_symbols> literal_lengths{};
  huffman_lengths(frequency.data(), literal_length_symbols, longest_code, literal_lengths.data());
  if (std::count_if(literal_lengths.begin(), literal_lengths.end(), [](std::uint8_t l) { return l != 0; }) < 2) {
    // Only the end of block: a second code of length 1 makes the code whole, as inflaters require.
    literal_lengths[end_of_block] = 1;
    literal_lengths[0] = 1;
  }
  int literal_count = literal_length_symbols;
  while (literal_count > 257 && literal_lengths[static_cast<std::size_t>(literal_count - 1)] == 0) --literal_count;
  // Two distance codes of length 1, a whole code: only code 0 (distance 1) is used.
  constexpr int distance_count = 2;

  // The code lengths of both codes as one sequence, run-length coded with symbols 16 (the previous length 3-6
  // times), 17 (3-10 zeros) and 18 (11-138 zeros); a token is its symbol and its extra bits' value << 5.
  std::array<std::uint8_t, literal_length_symbols + distance_count> sequence{};
  std::copy_n(literal_lengths.begin(), literal_count, sequence.begin());
  sequence[static_cast<std::size_t>(literal_count)] = 1;
  sequence[static_cast<std::size_t>(literal_count) + 1] = 1;
  const int sequence_length = literal_count + distance_count;
  std::vector<std::uint16_t> length_tokens;
  std::array<std::uint32_t, code_length_symbols> length_frequency{};
  for (int k = 0; k < sequence_length;) {
    const int length = sequence[static_cast<std::size_t>(k)];
    int same = 1;
    while (k + same < sequence_length &&
           sequence[static_cast<std::size_t>(k) + static_cast<std::size_t>(same)] == length)
      ++same;
    if (length == 0 && same >= 3) {
      const int zeros = std::min(same, 138);
      const int symbol = zeros >= 11 ? 18 : 17;
      length_tokens.push_back(static_cast<std::uint16_t>(symbol | ((zeros - (symbol == 18 ? 11 : 3)) << 5)));
      ++length_frequency[static_cast<std::size_t>(symbol)];
      k += zeros;
    } else if (length != 0 && same >= 4) {
      const int repeats = std::min(same - 1, 6);
      length_tokens.push_back(static_cast<std::uint16_t>(length));
      length_tokens.push_back(static_cast<std::uint16_t>(16 | ((repeats - 3) << 5)));
      ++length_frequency[static_cast<std::size_t>(length)];
      ++length_frequency[16];
      k += 1 + repeats;
    } else {
      length_tokens.push_back(static_cast<std::uint16_t>(length));
      ++length_frequency[static_cast<std::size_t>(length)];
      ++k;
    }
  }
  std::array<std::uint8_t, code_length_symbols> length_code_lengths{};
  huffman_lengths(length_frequency.data(), code_length_symbols, longest_code_length_code, length_code_lengths.data());
  if (std::count_if(length_code_lengths.begin(), length_code_lengths.end(), [](std::uint8_t l) { return l != 0; }) <
      2) {
    // One code-length symbol only: give it a partner, two codes of length 1.
    *std::find(length_code_lengths.begin(), length_code_lengths.end(), std::uint8_t{0}) = 1;
    for (std::uint8_t& l : length_code_lengths)
      if (l != 0) l = 1;
  }
  constexpr std::array<int, code_length_symbols> order = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                          11, 4,  12, 3, 13, 2, 14, 1, 15};
  int order_count = code_length_symbols;
  while (order_count > 4 &&
         length_code_lengths[static_cast<std::size_t>(order[static_cast<std::size_t>(order_count - 1)])] == 0)
    --order_count;

  std::array<std::uint16_t, literal_length_symbols> literal_codes{};
  std::array<std::uint16_t, code_length_symbols> length_codes_{};
  canonical_codes(literal_lengths.data(), literal_length_symbols, literal_codes.data());
  canonical_codes(length_code_lengths.data(), code_length_symbols, length_codes_.data());

  out.put(final ? 1 : 0, 1);
  out.put(2, 2);  // dynamic Huffman codes
  out.put(static_cast<std::uint32_t>(literal_count - 257), 5);
  out.put(distance_count - 1, 5);
  out.put(static_cast<std::uint32_t>(order_count - 4), 4);
  for (int k = 0; k < order_count; ++k)
    out.put(length_code_lengths[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])], 3);
  constexpr std::array<int, code_length_symbols> extra_bits = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 3, 7};
  for (const std::uint16_t token : length_tokens) {
    const auto symbol = static_cast<std::size_t>(token & 31);
    out.put(length_codes_[symbol], length_code_lengths[symbol]);
    if (extra_bits[symbol] != 0) out.put(static_cast<std::uint32_t>(token >> 5), extra_bits[symbol]);
  }
  for (const std::uint32_t token : tokens) {
    if (token < run_token) {
      out.put(literal_codes[token], literal_lengths[token]);
      continue;
    }
    const LengthCode& code = lengths_of[token - run_token];
    out.put(literal_codes[code.symbol], literal_lengths[code.symbol]);
    if (code.extra_bits != 0) out.put(code.extra, code.extra_bits);
    out.put(0, 1);  // distance code 0: distance 1
  }
  out.put(literal_codes[end_of_block], literal_lengths[end_of_block]);
}

}  // namespace

void run_length_deflate(const unsigned char* data, std::size_t size, bool final, std::vector<unsigned char>& out) {
  const std::size_t blocks = std::max<std::size_t>(1, (size + block_bytes - 1) / block_bytes);
  // A literal's code is at most 15 bits and a block's codes a few hundred bytes: twice the input and 1 KiB a
  // block more than suffices. Not zeroed (make_unique_for_overwrite): only what is written is copied out.
  const std::size_t bound = 2 * size + 1024 * (blocks + 1);
  const auto buffer = std::make_unique_for_overwrite<unsigned char[]>(bound);
  BitWriter writer(buffer.get());
  std::vector<std::uint32_t> tokens;
  tokens.reserve(std::min(size, block_bytes));
  for (std::size_t block = 0; block < blocks; ++block) {
    const std::size_t first = block * block_bytes;
    const std::size_t last = std::min(size, first + block_bytes);
    write_block(data, first, last, final && block + 1 == blocks, writer, tokens);
  }
  if (!final) {
    // An empty stored block: BFINAL 0, BTYPE 00, to the byte boundary, LEN 0 and NLEN 0xffff (zlib's sync flush).
    writer.put(0, 3);
    writer.align();
    constexpr std::array<unsigned char, 4> empty_stored = {0, 0, 0xff, 0xff};
    writer.bytes(empty_stored.data(), empty_stored.size());
  } else {
    writer.align();
  }
  out.insert(out.end(), buffer.get(), writer.end());
}

}  // namespace glint::image_io_detail
