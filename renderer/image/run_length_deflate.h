#pragma once
// glint's own deflate encoder for PNG level 1 (docs/dev/architecture.md, "Run-length deflate"): runs of the previous
// byte and literals, Huffman coded per block, what zlib makes with its Z_RLE strategy, at about twice the speed of
// zlib's level 1 on filtered renders and a quarter smaller.
#include <cstddef>
#include <vector>

namespace glint::image_io_detail {

// Appends the raw deflate data (RFC 1951, no zlib header) of `size` bytes at `data` to `out`: dynamic Huffman
// blocks whose matches are all at distance 1. With `final`, the last block is marked final and the data ends on
// a byte boundary; without, it ends with an empty stored block, as zlib's Z_SYNC_FLUSH does, so that streams made
// apart can be laid end to end (the PNG writer's segments). Each stream starts with no history of its own.
void run_length_deflate(const unsigned char* data, std::size_t size, bool final, std::vector<unsigned char>& out);

}  // namespace glint::image_io_detail
