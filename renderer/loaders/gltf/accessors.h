#pragma once
// glTF accessors: their elements read from the bufferViews' bytes (matrix column padding, sparse
// substitution, normalised integers mapped to floats), and the checks the validator makes of those bytes
// (NaN and infinities, declared min/max, index ranges and primitive restart, unit normals and tangents).
// Private to the glTF loader.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "renderer/loaders/gltf/loaded_gltf.h"

namespace glint::gltf {

struct AccessorData {
  std::size_t count = 0;
  std::size_t components = 0;
  std::vector<double> values;  // count x components, normalised integers mapped to [0,1] / [-1,1]
  double at(std::size_t element, std::size_t component) const { return values[element * components + component]; }
};

// How one element's components lie in a bufferView: matrix columns start on 4-byte boundaries.
struct ElementLayout {
  int component_type = 0;
  std::size_t components = 0, rows = 0, component_size = 0, column_bytes = 0;
  bool matrix = false;
};

// One accessor's elements where they are, in the buffer tinygltf holds: reading element e converts its
// components without copying the accessor. A sparse accessor keeps only its substitutions beside that (a sorted
// index list and their values), so an accessor of 2^24 elements with no bufferView costs what its file holds, not
// 2^24 elements of doubles (docs/robustness.md, "Bad and hostile files").
class AccessorElements {
 public:
  std::size_t count = 0;
  std::size_t components = 0;

  // Element e's components into out[0 .. components), normalised unless the elements were asked for raw.
  void get(std::size_t e, double* out) const;

 private:
  friend class AccessorReader;
  bool sparse_ = false;
  const unsigned char* bytes_ = nullptr;  // element 0; null: all zeros (no bufferView)
  std::size_t stride_ = 0;
  ElementLayout layout_;
  bool normalized_ = false;
  std::vector<std::size_t> sparse_indices_;  // sparse accessors only: the substituted elements, increasing
  std::vector<double> sparse_values_;        // and their components, sparse_indices_.size() x components
};

class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, const std::string& file) : model_(model), file_(file) {}

  // Every element of accessor `index`, sparse substitution applied; raw (not normalised) when `raw`.
  // The byte ranges were checked against the declared lengths by the document checker, and the buffers
  // against those lengths when they were read; the checks here guard what tinygltf itself produced.
  AccessorElements elements(std::size_t index, bool raw = false) const;
  // The same, copied out as doubles: for the small accessors of animations and skins.
  AccessorData read(std::size_t index, bool raw = false) const;

  std::span<const unsigned char> view_bytes(const tinygltf::BufferView& view, const std::string& path) const;

 private:
  AccessorElements dense_elements(std::size_t index, bool raw) const;
  // The sparse substitutions of `accessor` (of `count` elements of `components`), checked: indices increasing
  // and in range, data inside its bufferViews.
  void read_sparse(const tinygltf::Accessor& accessor, const std::string& path, bool normalized,
                   std::size_t element_size, std::size_t count, std::size_t components,
                   std::vector<std::size_t>& indices, std::vector<double>& values) const;

  const tinygltf::Model& model_;
  const std::string& file_;
};

// Data checks: what the validator finds in the bytes. Every accessor with data (finite floats, declared
// min/max), then every primitive (indices in range and never the restart value, unit NORMAL and TANGENT
// vectors). Throws InputError at the first problem.
void check_gltf_data(const LoadedGltf& loaded, const AccessorReader& reader);

}  // namespace glint::gltf
