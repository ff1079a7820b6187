// The set Q-network. For one set of m items x_1 .. x_m (F features each) and the state's globals g (G):
//
//   encoder, per item:  a_i = ReLU(W1 x_i + b1),  h_i = ReLU(W2 a_i + b2)                          (H)
//   [attention:         q_i = Wq h_i,  k_i = Wk h_i,  v_i = Wv h_i,
//                       p_ji = softmax_j(k_j . q_i / sqrt(H)),  h_i <- h_i + Wo sum_j p_ji v_j ]
//   context, per set:   c = ReLU(Wc [mean_i h_i ; max_i h_i ; g] + bc)                            (C)
//   scorer, per item:   z_i = ReLU(Ws1h h_i + Ws1c c + bs1),  y_i = ReLU(Ws2 z_i + bs2)            (S)
//                       Q_i = wo . y_i + bo
//
// with W_s1 = [Ws1h Ws1c]: the context's part u = Ws1c c + bs1 is computed once per set. The max is taken
// feature by feature.
//
// Backward, from dQ_k for one chosen item k of each set (s = 1 / sqrt(H), 1[.] the ReLU's derivative):
//
//   dy_k = wo dQ_k,  dz'_k = dy_k 1[y_k > 0],  dz_k = Ws2^T dz'_k 1[z_k > 0]
//   dh_k += Ws1h^T dz_k,  dc = Ws1c^T dz_k 1[c > 0],  [dmean; dmax; dg] = Wc^T dc
//   dh_i += dmean / m for every item i, dh_i += dmax (feature by feature) for the item that attains the max
//   [attention, with H' = h + Wo O, O_i = sum_j p_ji v_j:
//     dO = Wo^T dH',  dV = dO P^T,  dP = V^T dO,  dS_ji = p_ji (dP_ji - sum_l p_li dP_li),
//     dQ = s K dS,  dK = s Q dS^T,  dh = dH' + Wq^T dQ + Wk^T dK + Wv^T dV]
//   da_i = W2^T (dh_i 1[h_i > 0]) 1[a_i > 0]
//
// and every weight's gradient the sum over the columns of (its output's gradient) x (its input)^T. A tie in
// the max sends the gradient to the first item that attains it (a subgradient).
//
// Layout: a range of sets is evaluated at once, each activation a column-major (width x items) matrix with
// one column per item, so that a layer is one GEMM over all the items of the range; the batch's row-major
// (items x F) input is already the column-major F x items matrix the first layer needs. Weights are
// row-major blocks of the flat parameter vector, read through Eigen::Maps.

#include "uavsim/nn/set_q_network.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"
#include "uavsim/nn/init.hpp"

namespace uavsim::nn {

void pin_gemm_blocking() {
  set_gemm_blocking(kGemmBlockingCacheBytes[0], kGemmBlockingCacheBytes[1], kGemmBlockingCacheBytes[2]);
}

void set_gemm_blocking(long l1_bytes, long l2_bytes, long l3_bytes) { Eigen::setCpuCacheSizes(l1_bytes, l2_bytes, l3_bytes); }

std::array<long, 3> gemm_blocking() { return {Eigen::l1CacheSize(), Eigen::l2CacheSize(), Eigen::l3CacheSize()}; }

namespace {

template <typename T>
using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Mat = Eigen::Map<ColMat<T>>;
template <typename T>
using CMat = Eigen::Map<const ColMat<T>>;
template <typename T>
using Weight = Eigen::Map<const RowMatrix<T>, 0, Eigen::OuterStride<>>;
template <typename T>
using Grad = Eigen::Map<RowMatrix<T>, 0, Eigen::OuterStride<>>;
template <typename T>
using Vec = Eigen::Map<Vector<T>>;
template <typename T>
using CVec = Eigen::Map<const Vector<T>>;
template <typename T>
using RowVec = Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>;

// Tape memory is aligned to 64 bytes: Eigen splits a loop into a scalar head, SIMD packets and a scalar
// tail by the address of the data, and the two paths round differently (a scalar std::exp against the
// packet polynomial, a sequential sum against a packet one). With aligned buffers the split depends on
// indices only, so a chunk gives the same bits on any thread, whatever the heap hands that thread.
constexpr std::size_t kAlignment = 64;
constexpr std::size_t kAlignmentValues = 16;  // per-set blocks start at multiples of this many values

template <typename T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kAlignment))); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(kAlignment)); }
  template <typename U>
  bool operator==(const AlignedAllocator<U>&) const { return true; }
};

template <typename T>
using Buffer = std::vector<T, AlignedAllocator<T>>;

// A buffer of at least n values: grows, never shrinks, so that a warm tape allocates nothing.
template <typename T>
T* sized(Buffer<T>& buffer, std::size_t n) {
  if (buffer.size() < n) buffer.resize(n);
  return buffer.data();
}

std::size_t padded(std::size_t n) { return (n + kAlignmentValues - 1) / kAlignmentValues * kAlignmentValues; }

std::size_t product(int a, int b) { return static_cast<std::size_t>(a) * static_cast<std::size_t>(b); }

// Offsets of the blocks in the flat vector (parameter_layout()'s order).
struct Offsets {
  std::size_t enc1_w, enc1_b, enc2_w, enc2_b, qkv_w, att_out_w, ctx_w, ctx_b, s1_w, s1_b, s2_w, s2_b, out_w, out_b;
};

Offsets offsets_of(const std::vector<ParameterBlock>& blocks, bool attention) {
  Offsets o{};
  std::size_t i = 0;
  o.enc1_w = blocks[i++].offset;
  o.enc1_b = blocks[i++].offset;
  o.enc2_w = blocks[i++].offset;
  o.enc2_b = blocks[i++].offset;
  if (attention) {
    o.qkv_w = blocks[i++].offset;
    o.att_out_w = blocks[i++].offset;
  }
  o.ctx_w = blocks[i++].offset;
  o.ctx_b = blocks[i++].offset;
  o.s1_w = blocks[i++].offset;
  o.s1_b = blocks[i++].offset;
  o.s2_w = blocks[i++].offset;
  o.s2_b = blocks[i++].offset;
  o.out_w = blocks[i++].offset;
  o.out_b = blocks[i++].offset;
  return o;
}

void check_range(const char* what, int value, int low, int high) {
  if (value < low || value > high) {
    throw InputError(std::string("set Q-network: ") + what + " = " + std::to_string(value) + ", must be in [" +
                     std::to_string(low) + ", " + std::to_string(high) + "]");
  }
}

constexpr int kMaxWidth = 4096;

}  // namespace

std::string_view to_string(Architecture architecture) {
  return architecture == Architecture::attention ? "attention" : "pooled";
}

Architecture architecture_from_string(std::string_view name) {
  if (name == "pooled") return Architecture::pooled;
  if (name == "attention") return Architecture::attention;
  throw InputError("unknown set Q-network architecture '" + std::string(name) + "': the architectures are pooled, attention");
}

void SetQConfig::validate() const {
  check_range("item_features", item_features, 1, kMaxWidth);
  check_range("global_features", global_features, 0, kMaxWidth);
  check_range("encoder_width", encoder_width, 1, kMaxWidth);
  check_range("context_width", context_width, 1, kMaxWidth);
  check_range("scorer_width", scorer_width, 1, kMaxWidth);
  if (architecture != Architecture::pooled && architecture != Architecture::attention) {
    throw InputError("set Q-network: architecture = " + std::to_string(static_cast<int>(architecture)) +
                     ", must be pooled or attention");
  }
}

std::vector<ParameterBlock> parameter_layout(const SetQConfig& config) {
  config.validate();
  const int f = config.item_features, g = config.global_features, h = config.encoder_width;
  const int c = config.context_width, s = config.scorer_width;
  std::vector<ParameterBlock> blocks;
  std::size_t offset = 0;
  auto add = [&](const char* name, int rows, int cols) {
    blocks.push_back({name, rows, cols, offset});
    offset += blocks.back().size();
  };
  add("encoder.1.weight", h, f);
  add("encoder.1.bias", h, 1);
  add("encoder.2.weight", h, h);
  add("encoder.2.bias", h, 1);
  if (config.architecture == Architecture::attention) {
    add("attention.qkv.weight", 3 * h, h);
    add("attention.out.weight", h, h);
  }
  add("context.weight", c, 2 * h + g);
  add("context.bias", c, 1);
  add("scorer.1.weight", s, h + c);
  add("scorer.1.bias", s, 1);
  add("scorer.2.weight", s, s);
  add("scorer.2.bias", s, 1);
  add("scorer.out.weight", 1, s);
  add("scorer.out.bias", 1, 1);
  return blocks;
}

std::size_t parameter_count(const SetQConfig& config) {
  const auto blocks = parameter_layout(config);
  return blocks.back().offset + blocks.back().size();
}

// ---- the tape ---------------------------------------------------------------------------------------

template <typename Scalar>
struct SetQTape<Scalar>::Impl {
  // The range of the last forward pass.
  const Scalar* items = nullptr;  // its first item, row-major
  int sets = 0;
  int item_count = 0;
  bool chosen_mode = false;
  std::vector<int> offsets;       // sets + 1, relative to the range's first item
  Buffer<int> chosen;             // per set: the chosen item's column in the range, -1 for an empty set
  Buffer<int> argmax;             // H x sets: the item (within its set) that attains each feature's max
  std::vector<std::size_t> prob_offsets;  // sets + 1: where each set's m x m attention matrix starts (padded)
  // Activations, one column per item (or per set).
  Buffer<Scalar> a1, e, qkv, probs, att, hf, pool, ctx, u, g, z1, z2, q;
  // Gradients of the backward pass; bias_sum, a bias's gradient before it is added to the caller's.
  Buffer<Scalar> dq, dz2, dz1, dg, dctx, dpool, dhf, datt, dqkv, dprobs, de, da1, bias_sum;
};

template <typename Scalar>
SetQTape<Scalar>::SetQTape() = default;
template <typename Scalar>
SetQTape<Scalar>::~SetQTape() = default;
template <typename Scalar>
SetQTape<Scalar>::SetQTape(SetQTape&&) noexcept = default;
template <typename Scalar>
SetQTape<Scalar>& SetQTape<Scalar>::operator=(SetQTape&&) noexcept = default;

// ---- the network ------------------------------------------------------------------------------------

template <typename Scalar>
SetQNetwork<Scalar>::SetQNetwork(const Config& config)
    : config_(config), blocks_(parameter_layout(config)),
      parameters_(blocks_.back().offset + blocks_.back().size(), Scalar(0)) {
  pin_gemm_blocking();
}

template <typename Scalar>
SetQNetwork<Scalar>::SetQNetwork(const Config& config, Rng& rng) : SetQNetwork(config) {
  initialise(rng);
}

template <typename Scalar>
SetQNetwork<Scalar>::SetQNetwork(const SetQNetwork& other)
    : config_(other.config_), blocks_(other.blocks_), parameters_(other.parameters_) {
  pin_gemm_blocking();
}

template <typename Scalar>
SetQNetwork<Scalar>& SetQNetwork<Scalar>::operator=(const SetQNetwork& other) {
  if (this != &other) {
    config_ = other.config_;
    blocks_ = other.blocks_;
    parameters_ = other.parameters_;
  }
  return *this;
}

template <typename Scalar>
SetQNetwork<Scalar>::SetQNetwork(SetQNetwork&&) noexcept = default;
template <typename Scalar>
SetQNetwork<Scalar>& SetQNetwork<Scalar>::operator=(SetQNetwork&&) noexcept = default;
template <typename Scalar>
SetQNetwork<Scalar>::~SetQNetwork() = default;

template <typename Scalar>
void SetQNetwork<Scalar>::initialise(Rng& rng) {
  std::fill(parameters_.begin(), parameters_.end(), Scalar(0));
  for (const ParameterBlock& b : blocks_) {
    if (b.cols == 1 && b.name.ends_with(".bias")) continue;  // biases start at zero
    std::span<Scalar> w(parameters_.data() + b.offset, b.size());
    if (b.name == "scorer.out.weight") {
      xavier_uniform(w, b.cols, b.rows, rng);
    } else if (b.name == "attention.qkv.weight") {
      xavier_uniform(w, b.cols, b.cols, rng);  // three H x H matrices stacked
    } else if (b.name == "attention.out.weight") {
      xavier_uniform(w, b.cols, b.rows, rng);
    } else {
      he_uniform(w, b.cols, rng);  // a ReLU follows
    }
  }
}

template <typename Scalar>
const ParameterBlock& SetQNetwork<Scalar>::block(std::string_view name) const {
  for (const ParameterBlock& b : blocks_) {
    if (b.name == name) return b;
  }
  throw std::invalid_argument("set Q-network: no parameter block named '" + std::string(name) + "'");
}

template <typename Scalar>
void SetQNetwork<Scalar>::set_parameters(std::span<const Scalar> values) {
  if (values.size() != parameters_.size()) {
    throw std::invalid_argument("set Q-network: " + std::to_string(values.size()) + " parameters given, the network has " +
                                std::to_string(parameters_.size()));
  }
  std::copy(values.begin(), values.end(), parameters_.begin());
}

template <typename Scalar>
void SetQNetwork<Scalar>::check_same_config(const SetQNetwork& other, const char* what) const {
  if (!(other.config_ == config_)) {
    throw std::invalid_argument(std::string("set Q-network: ") + what + " from a network of another configuration");
  }
}

template <typename Scalar>
void SetQNetwork<Scalar>::copy_from(const SetQNetwork& other) {
  check_same_config(other, "copy");
  parameters_ = other.parameters_;
}

template <typename Scalar>
void SetQNetwork<Scalar>::blend_from(const SetQNetwork& other, Scalar tau) {
  check_same_config(other, "Polyak averaging");
  if (!(tau >= Scalar(0) && tau <= Scalar(1))) {
    throw std::invalid_argument("set Q-network: Polyak tau = " + std::to_string(tau) + ", must be in [0, 1]");
  }
  // A plain loop over the flat vector, not Eigen: the bits must not depend on where the heap put it (see
  // Adam::step).
  const Scalar keep = Scalar(1) - tau;
  for (std::size_t i = 0; i < parameters_.size(); ++i) parameters_[i] = tau * other.parameters_[i] + keep * parameters_[i];
}

template <typename Scalar>
std::span<const Scalar> SetQNetwork<Scalar>::q_values(ItemsRef<Scalar> items, VectorRef<Scalar> globals) {
  const int f = config_.item_features;
  if (items.rows() < 1 || items.cols() != f) {
    throw std::invalid_argument("set Q-network: q_values of a " + std::to_string(items.rows()) + " x " +
                                std::to_string(items.cols()) + " set; it takes m >= 1 rows of " + std::to_string(f) +
                                " features");
  }
  if (globals.size() != config_.global_features) {
    throw std::invalid_argument("set Q-network: q_values with " + std::to_string(globals.size()) +
                                " global features; it takes " + std::to_string(config_.global_features));
  }
  const int m = static_cast<int>(items.rows());
  const Scalar* data = items.data();
  if (items.outerStride() != f && m > 1) {  // rows of a wider matrix: made contiguous
    if (acting_items_.size() < product(m, f)) acting_items_.resize(product(m, f));
    Scalar* copy = acting_items_.data();
    for (int i = 0; i < m; ++i) std::copy_n(items.data() + i * items.outerStride(), f, copy + product(i, f));
    data = copy;
  }
  if (!acting_tape_) acting_tape_ = std::make_unique<SetQTape<Scalar>>();
  if (!acting_tape_->impl_) acting_tape_->impl_ = std::make_unique<typename SetQTape<Scalar>::Impl>();
  Scalar* q = sized(acting_tape_->impl_->q, static_cast<std::size_t>(m));
  const int offsets[2] = {0, m};
  forward(data, offsets, globals.data(), 0, 1, nullptr, *acting_tape_, q);
  return {q, static_cast<std::size_t>(m)};
}

template <typename Scalar>
void SetQNetwork<Scalar>::forward_all(const SetBatch<Scalar>& batch, int first, int last, SetQTape<Scalar>& tape,
                                      std::span<Scalar> q) const {
  if (batch.item_features() != config_.item_features || batch.global_features() != config_.global_features) {
    throw std::invalid_argument("set Q-network: a batch of other feature sizes");
  }
  if (first < 0 || last < first || last > batch.set_count()) {
    throw std::invalid_argument("set Q-network: sets [" + std::to_string(first) + ", " + std::to_string(last) +
                                ") of a batch of " + std::to_string(batch.set_count()));
  }
  const auto offsets = batch.offsets();
  if (q.size() != static_cast<std::size_t>(offsets[last] - offsets[first])) {
    throw std::invalid_argument("set Q-network: forward_all writes " + std::to_string(offsets[last] - offsets[first]) +
                                " values, the span has " + std::to_string(q.size()));
  }
  forward(batch.items_data(), offsets.data(), batch.globals_data(), first, last, nullptr, tape, q.data());
}

template <typename Scalar>
void SetQNetwork<Scalar>::forward_chosen(const SetBatch<Scalar>& batch, int first, int last,
                                         std::span<const int> chosen, SetQTape<Scalar>& tape,
                                         std::span<Scalar> q) const {
  if (batch.item_features() != config_.item_features || batch.global_features() != config_.global_features) {
    throw std::invalid_argument("set Q-network: a batch of other feature sizes");
  }
  if (first < 0 || last < first || last > batch.set_count()) {
    throw std::invalid_argument("set Q-network: sets [" + std::to_string(first) + ", " + std::to_string(last) +
                                ") of a batch of " + std::to_string(batch.set_count()));
  }
  const auto sets = static_cast<std::size_t>(last - first);
  if (chosen.size() != sets || q.size() != sets) {
    throw std::invalid_argument("set Q-network: forward_chosen over " + std::to_string(sets) + " sets with " +
                                std::to_string(chosen.size()) + " chosen items and " + std::to_string(q.size()) +
                                " outputs");
  }
  for (int b = first; b < last; ++b) {
    const int m = batch.item_count(b), k = chosen[static_cast<std::size_t>(b - first)];
    if (m > 0 && (k < 0 || k >= m)) {
      throw std::invalid_argument("set Q-network: item " + std::to_string(k) + " chosen in set " + std::to_string(b) +
                                  " of " + std::to_string(m) + " items");
    }
  }
  forward(batch.items_data(), batch.offsets().data(), batch.globals_data(), first, last, chosen.data(), tape,
          q.data());
}

// ---- the passes, stage by stage ---------------------------------------------------------------------

namespace {

// One network's sizes and parameters, as the stages of its passes read them.
template <typename Scalar>
struct Layers {
  int f, g, h, c, s, p;  // item features, globals, encoder, context and scorer widths; p = 2h + g, pooled
  bool attention;
  Offsets o;
  const Scalar* w;
  Weight<Scalar> weight(std::size_t offset, int rows, int cols, int stride) const {
    return Weight<Scalar>(w + offset, rows, cols, Eigen::OuterStride<>(stride));
  }
  CVec<Scalar> bias(std::size_t offset, int rows) const { return CVec<Scalar>(w + offset, rows); }
};

template <typename Scalar>
Layers<Scalar> layers_of(const SetQConfig& config, const std::vector<ParameterBlock>& blocks, const Scalar* w) {
  const bool attention = config.architecture == Architecture::attention;
  return {config.item_features, config.global_features,  config.encoder_width,
          config.context_width, config.scorer_width,      2 * config.encoder_width + config.global_features,
          attention,            offsets_of(blocks, attention), w};
}

// Where a pass writes its gradient: the caller's flat vector, block by block.
template <typename Scalar>
struct Gradient {
  Scalar* g;
  Grad<Scalar> operator()(std::size_t offset, int rows, int cols, int stride) const {
    return Grad<Scalar>(g + offset, rows, cols, Eigen::OuterStride<>(stride));
  }
};

// The stages below take the tape's Impl as `Tape` (SetQTape's private part, named by the friend network).

// Encoder: a1 = ReLU(W1 x + b1), e = ReLU(W2 a1 + b2), over every item of the range. Each layer's output
// starts as its bias and the GEMM adds into it: Eigen would otherwise zero the output first, then the bias
// would take another pass.
template <typename Scalar, typename Tape>
void encode(const Layers<Scalar>& L, Tape& t) {
  const int h = L.h, n = t.item_count;
  const CMat<Scalar> x(t.items, L.f, n);
  Mat<Scalar> a1(sized(t.a1, product(h, n)), h, n);
  a1.colwise() = L.bias(L.o.enc1_b, h);
  a1.noalias() += L.weight(L.o.enc1_w, h, L.f, L.f) * x;
  a1 = a1.cwiseMax(Scalar(0));
  Mat<Scalar> e(sized(t.e, product(h, n)), h, n);
  e.colwise() = L.bias(L.o.enc2_b, h);
  e.noalias() += L.weight(L.o.enc2_w, h, h, h) * a1;
  e = e.cwiseMax(Scalar(0));
}

// Self-attention, set by set (the attention architecture): returns the data of its output h + Wo O.
template <typename Scalar, typename Tape>
const Scalar* attend(const Layers<Scalar>& L, Tape& t) {
  const int h = L.h, n = t.item_count, sets = t.sets;
  const CMat<Scalar> e(t.e.data(), h, n);
  Mat<Scalar> qkv(sized(t.qkv, product(3 * h, n)), 3 * h, n);
  qkv.noalias() = L.weight(L.o.qkv_w, 3 * h, h, h) * e;
  t.prob_offsets.resize(static_cast<std::size_t>(sets) + 1);
  t.prob_offsets[0] = 0;
  for (int b = 0; b < sets; ++b) {
    const int m = t.offsets[b + 1] - t.offsets[b];
    t.prob_offsets[b + 1] = t.prob_offsets[b] + padded(product(m, m));
  }
  Scalar* probs = sized(t.probs, t.prob_offsets[sets]);
  Mat<Scalar> att(sized(t.att, product(h, n)), h, n);
  const Scalar scale = Scalar(1) / std::sqrt(static_cast<Scalar>(h));
  for (int b = 0; b < sets; ++b) {
    const int begin = t.offsets[b], m = t.offsets[b + 1] - begin;
    if (m == 0) continue;
    Mat<Scalar> prob(probs + t.prob_offsets[b], m, m);  // column i: the weights of item i's query
    prob.noalias() = (scale * qkv.block(h, begin, h, m).transpose()) * qkv.block(0, begin, h, m);
    for (int i = 0; i < m; ++i) {
      auto column = prob.col(i);
      column = (column.array() - column.maxCoeff()).exp();  // shifted by the max: no overflow
      column /= column.sum();
    }
    att.middleCols(begin, m).noalias() = qkv.block(2 * h, begin, h, m) * prob;
  }
  Mat<Scalar> hf(sized(t.hf, product(h, n)), h, n);
  hf = e;
  hf.noalias() += L.weight(L.o.att_out_w, h, h, h) * att;
  return hf.data();
}

// Pooling (mean and feature-wise max of each set, then its globals) and the context c, with the
// scorer's per-set part u = Ws1c c + bs1.
template <typename Scalar, typename Tape>
void pool_and_context(const Layers<Scalar>& L, Tape& t, const Scalar* hf_data, const Scalar* globals, int first) {
  const int h = L.h, g = L.g, c = L.c, s = L.s, p = L.p, n = t.item_count, sets = t.sets;
  const CMat<Scalar> hf(hf_data, h, n);
  Mat<Scalar> pool(sized(t.pool, product(p, sets)), p, sets);
  int* argmax = sized(t.argmax, product(h, sets));
  for (int b = 0; b < sets; ++b) {
    const int begin = t.offsets[b], m = t.offsets[b + 1] - begin;
    auto column = pool.col(b);
    if (m == 0) {
      column.head(2 * h).setZero();  // no item: a summary of zeros (its Q-values are never asked for)
    } else {
      column.head(h) = hf.middleCols(begin, m).rowwise().sum() / static_cast<Scalar>(m);
      Scalar* best = column.data() + h;
      int* arg = argmax + product(b, h);
      const Scalar* item = hf_data + product(begin, h);
      std::copy_n(item, h, best);
      std::fill_n(arg, h, 0);
      for (int j = 1; j < m; ++j) {
        item += h;
        for (int r = 0; r < h; ++r) {  // branch-free, so that it vectorises
          const bool larger = item[r] > best[r];  // strict: a tie keeps the first item
          best[r] = larger ? item[r] : best[r];
          arg[r] = larger ? j : arg[r];
        }
      }
    }
    if (g > 0) column.tail(g) = CVec<Scalar>(globals + product(first + b, g), g);
  }
  Mat<Scalar> ctx(sized(t.ctx, product(c, sets)), c, sets);
  ctx.colwise() = L.bias(L.o.ctx_b, c);
  ctx.noalias() += L.weight(L.o.ctx_w, c, p, p) * pool;
  ctx = ctx.cwiseMax(Scalar(0));
  Mat<Scalar> u(sized(t.u, product(s, sets)), s, sets);
  u.colwise() = L.bias(L.o.s1_b, s);
  u.noalias() += L.weight(L.o.s1_w + static_cast<std::size_t>(h), s, c, h + c) * ctx;
}

// Scorer: on the chosen item of each set (`chosen` not null), or on every item; Q into `q`.
template <typename Scalar, typename Tape>
void score(const Layers<Scalar>& L, Tape& t, const Scalar* hf_data, const int* chosen, Scalar* q) {
  const int h = L.h, s = L.s, n = t.item_count, sets = t.sets;
  const CMat<Scalar> hf(hf_data, h, n), u(t.u.data(), s, sets);
  const int columns = chosen != nullptr ? sets : n;
  Mat<Scalar> z1(sized(t.z1, product(s, columns)), s, columns);
  const auto ws1h = L.weight(L.o.s1_w, s, h, h + L.c);
  if (chosen != nullptr) {
    Mat<Scalar> gathered(sized(t.g, product(h, sets)), h, sets);
    int* chosen_column = sized(t.chosen, static_cast<std::size_t>(sets));
    for (int b = 0; b < sets; ++b) {
      const int begin = t.offsets[b], m = t.offsets[b + 1] - begin;
      if (m == 0) {
        chosen_column[b] = -1;
        gathered.col(b).setZero();
      } else {
        chosen_column[b] = begin + chosen[b];
        gathered.col(b) = hf.col(chosen_column[b]);
      }
    }
    z1 = u;
    z1.noalias() += ws1h * gathered;
  } else {
    for (int b = 0; b < sets; ++b) {
      const int begin = t.offsets[b], m = t.offsets[b + 1] - begin;
      if (m > 0) z1.middleCols(begin, m).colwise() = u.col(b);
    }
    z1.noalias() += ws1h * hf;
  }
  z1 = z1.cwiseMax(Scalar(0));
  Mat<Scalar> z2(sized(t.z2, product(s, columns)), s, columns);
  z2.colwise() = L.bias(L.o.s2_b, s);
  z2.noalias() += L.weight(L.o.s2_w, s, s, s) * z1;
  z2 = z2.cwiseMax(Scalar(0));
  RowVec<Scalar> qv(q, columns);
  qv.setConstant(L.w[L.o.out_b]);
  qv.noalias() += L.weight(L.o.out_w, 1, s, s) * z2;
  if (chosen != nullptr) {
    for (int b = 0; b < sets; ++b) {
      if (t.chosen[static_cast<std::size_t>(b)] < 0) q[b] = Scalar(0);
    }
  }
}

// A ReLU's derivative applied to the gradient of its output.
template <typename OutputGradient, typename Output>
void relu_mask(OutputGradient& gradient_of_output, const Output& output) {
  using Scalar = typename Output::Scalar;
  gradient_of_output.array() *= (output.array() > Scalar(0)).template cast<Scalar>();
}

// A bias's gradient is its output's gradient summed over the columns: summed in the (aligned) tape, then
// added to the caller's memory element by element, which rounds alike on any path.
template <typename Scalar, typename Tape, typename Output>
void add_bias_gradient(Tape& t, const Gradient<Scalar>& gradient, std::size_t offset, const Output& d_output) {
  Vec<Scalar> sum(sized(t.bias_sum, static_cast<std::size_t>(d_output.rows())), d_output.rows());
  sum = d_output.rowwise().sum();
  Vec<Scalar>(gradient.g + offset, d_output.rows()) += sum;
}

// Backward through the scorer, from dQ of the chosen items: into its weights, and dg (the chosen items'
// h) and dctx (the context's, through its ReLU) on the tape.
template <typename Scalar, typename Tape>
void score_backward(const Layers<Scalar>& L, Tape& t, std::span<const Scalar> dq, const Gradient<Scalar>& grad) {
  const int h = L.h, c = L.c, s = L.s, sets = t.sets;
  RowVec<Scalar> dqv(sized(t.dq, static_cast<std::size_t>(sets)), sets);
  for (int b = 0; b < sets; ++b) dqv[b] = t.chosen[static_cast<std::size_t>(b)] < 0 ? Scalar(0) : dq[b];
  const CMat<Scalar> z1(t.z1.data(), s, sets), z2(t.z2.data(), s, sets), ctx(t.ctx.data(), c, sets);
  const CMat<Scalar> gathered(t.g.data(), h, sets);
  RowVec<Scalar>(grad.g + L.o.out_w, s).noalias() += dqv * z2.transpose();
  grad.g[L.o.out_b] += dqv.sum();
  Mat<Scalar> dz2(sized(t.dz2, product(s, sets)), s, sets);
  dz2.noalias() = L.weight(L.o.out_w, 1, s, s).transpose() * dqv;
  relu_mask(dz2, z2);
  grad(L.o.s2_w, s, s, s).noalias() += dz2 * z1.transpose();
  add_bias_gradient(t, grad, L.o.s2_b, dz2);
  Mat<Scalar> dz1(sized(t.dz1, product(s, sets)), s, sets);
  dz1.noalias() = L.weight(L.o.s2_w, s, s, s).transpose() * dz2;
  relu_mask(dz1, z1);
  grad(L.o.s1_w, s, h, h + c).noalias() += dz1 * gathered.transpose();
  grad(L.o.s1_w + static_cast<std::size_t>(h), s, c, h + c).noalias() += dz1 * ctx.transpose();
  add_bias_gradient(t, grad, L.o.s1_b, dz1);
  Mat<Scalar> dg(sized(t.dg, product(h, sets)), h, sets);
  dg.noalias() = L.weight(L.o.s1_w, s, h, h + c).transpose() * dz1;
  Mat<Scalar> dctx(sized(t.dctx, product(c, sets)), c, sets);
  dctx.noalias() = L.weight(L.o.s1_w + static_cast<std::size_t>(h), s, c, h + c).transpose() * dz1;
  relu_mask(dctx, ctx);
}

// Backward through the context and the pooling: into the context's weights, and dhf, every item's
// gradient (the mean's share, the max's to the item that attained it, the scorer's to the chosen one).
template <typename Scalar, typename Tape>
Scalar* context_backward(const Layers<Scalar>& L, Tape& t, const Gradient<Scalar>& grad) {
  const int h = L.h, c = L.c, p = L.p, n = t.item_count, sets = t.sets;
  const CMat<Scalar> pool(t.pool.data(), p, sets), dctx(t.dctx.data(), c, sets), dg(t.dg.data(), h, sets);
  grad(L.o.ctx_w, c, p, p).noalias() += dctx * pool.transpose();
  add_bias_gradient(t, grad, L.o.ctx_b, dctx);
  Mat<Scalar> dpool(sized(t.dpool, product(2 * h, sets)), 2 * h, sets);  // the globals' part is not needed
  dpool.noalias() = L.weight(L.o.ctx_w, c, 2 * h, p).transpose() * dctx;
  Mat<Scalar> dhf(sized(t.dhf, product(h, n)), h, n);
  for (int b = 0; b < sets; ++b) {
    const int begin = t.offsets[b], m = t.offsets[b + 1] - begin;
    if (m == 0) continue;
    dhf.middleCols(begin, m).colwise() = dpool.col(b).head(h) / static_cast<Scalar>(m);
    const Scalar* dmax = dpool.col(b).data() + h;
    const int* arg = t.argmax.data() + product(b, h);
    for (int r = 0; r < h; ++r) dhf(r, begin + arg[r]) += dmax[r];
    dhf.col(t.chosen[static_cast<std::size_t>(b)]) += dg.col(b);
  }
  return dhf.data();
}

// Backward through the self-attention, from dhf (the gradient of h + Wo O): into its weights; returns
// the data of de, the encoder output's gradient.
template <typename Scalar, typename Tape>
Scalar* attention_backward(const Layers<Scalar>& L, Tape& t, const Scalar* dhf_data, const Gradient<Scalar>& grad) {
  const int h = L.h, n = t.item_count, sets = t.sets;
  const CMat<Scalar> e(t.e.data(), h, n), dhf(dhf_data, h, n);
  const CMat<Scalar> qkv(t.qkv.data(), 3 * h, n), att(t.att.data(), h, n);
  const Scalar scale = Scalar(1) / std::sqrt(static_cast<Scalar>(h));
  Mat<Scalar> de(sized(t.de, product(h, n)), h, n);
  de = dhf;  // the residual
  grad(L.o.att_out_w, h, h, h).noalias() += dhf * att.transpose();
  Mat<Scalar> datt(sized(t.datt, product(h, n)), h, n);
  datt.noalias() = L.weight(L.o.att_out_w, h, h, h).transpose() * dhf;
  Mat<Scalar> dqkv(sized(t.dqkv, product(3 * h, n)), 3 * h, n);
  int largest = 0;
  for (int b = 0; b < sets; ++b) largest = std::max(largest, t.offsets[b + 1] - t.offsets[b]);
  Scalar* dprobs = sized(t.dprobs, product(largest, largest));
  for (int b = 0; b < sets; ++b) {
    const int begin = t.offsets[b], m = t.offsets[b + 1] - begin;
    if (m == 0) continue;
    const CMat<Scalar> prob(t.probs.data() + t.prob_offsets[b], m, m);
    const auto d_out = datt.middleCols(begin, m);
    dqkv.block(2 * h, begin, h, m).noalias() = d_out * prob.transpose();
    Mat<Scalar> dscore(dprobs, m, m);
    dscore.noalias() = qkv.block(2 * h, begin, h, m).transpose() * d_out;
    for (int i = 0; i < m; ++i) {  // through the softmax of column i
      const Scalar inner = prob.col(i).dot(dscore.col(i));
      dscore.col(i) = (prob.col(i).array() * (dscore.col(i).array() - inner)).matrix();
    }
    dqkv.block(0, begin, h, m).noalias() = (scale * qkv.block(h, begin, h, m)) * dscore;
    dqkv.block(h, begin, h, m).noalias() = (scale * qkv.block(0, begin, h, m)) * dscore.transpose();
  }
  grad(L.o.qkv_w, 3 * h, h, h).noalias() += dqkv * e.transpose();
  de.noalias() += L.weight(L.o.qkv_w, 3 * h, h, h).transpose() * dqkv;
  return de.data();
}

// Backward through the encoder, from de (overwritten by its ReLU's mask): into its weights.
template <typename Scalar, typename Tape>
void encoder_backward(const Layers<Scalar>& L, Tape& t, Scalar* de_data, const Gradient<Scalar>& grad) {
  const int f = L.f, h = L.h, n = t.item_count;
  const CMat<Scalar> e(t.e.data(), h, n);
  Mat<Scalar> de(de_data, h, n);
  relu_mask(de, e);
  const CMat<Scalar> a1(t.a1.data(), h, n), x(t.items, f, n);
  grad(L.o.enc2_w, h, h, h).noalias() += de * a1.transpose();
  add_bias_gradient(t, grad, L.o.enc2_b, de);
  Mat<Scalar> da1(sized(t.da1, product(h, n)), h, n);
  da1.noalias() = L.weight(L.o.enc2_w, h, h, h).transpose() * de;
  relu_mask(da1, a1);
  grad(L.o.enc1_w, h, f, f).noalias() += da1 * x.transpose();
  add_bias_gradient(t, grad, L.o.enc1_b, da1);
}

}  // namespace

template <typename Scalar>
void SetQNetwork<Scalar>::forward(const Scalar* items, const int* offsets, const Scalar* globals, int first,
                                  int last, const int* chosen, SetQTape<Scalar>& tape, Scalar* q) const {
  if (!tape.impl_) tape.impl_ = std::make_unique<typename SetQTape<Scalar>::Impl>();
  auto& t = *tape.impl_;
  const Layers<Scalar> layers = layers_of(config_, blocks_, parameters_.data());
  const int sets = last - first;
  const int item0 = offsets[first];
  t.items = items + static_cast<std::ptrdiff_t>(item0) * layers.f;
  t.sets = sets;
  t.item_count = offsets[last] - item0;
  t.chosen_mode = chosen != nullptr;
  t.offsets.resize(static_cast<std::size_t>(sets) + 1);
  for (int b = 0; b <= sets; ++b) t.offsets[static_cast<std::size_t>(b)] = offsets[first + b] - item0;

  encode(layers, t);
  const Scalar* hf_data = layers.attention ? attend(layers, t) : t.e.data();
  pool_and_context(layers, t, hf_data, globals, first);
  score(layers, t, hf_data, chosen, q);
}

template <typename Scalar>
void SetQNetwork<Scalar>::backward_chosen(SetQTape<Scalar>& tape, std::span<const Scalar> dq,
                                          std::span<Scalar> gradient) const {
  if (!tape.impl_ || !tape.impl_->chosen_mode) {
    throw std::invalid_argument("set Q-network: backward_chosen needs the tape of a forward_chosen");
  }
  auto& t = *tape.impl_;
  const int sets = t.sets;
  if (dq.size() != static_cast<std::size_t>(sets) || gradient.size() != parameters_.size()) {
    throw std::invalid_argument("set Q-network: backward_chosen over " + std::to_string(sets) + " sets with " +
                                std::to_string(dq.size()) + " dQ values and a gradient of " +
                                std::to_string(gradient.size()) + " values, the network has " +
                                std::to_string(parameters_.size()));
  }
  const Layers<Scalar> layers = layers_of(config_, blocks_, parameters_.data());
  const Gradient<Scalar> grad{gradient.data()};
  score_backward(layers, t, dq, grad);
  Scalar* dhf = context_backward(layers, t, grad);
  Scalar* de = layers.attention ? attention_backward(layers, t, dhf, grad) : dhf;
  encoder_backward(layers, t, de, grad);
}

template class SetQTape<float>;
template class SetQTape<double>;
template class SetQNetwork<float>;
template class SetQNetwork<double>;

}  // namespace uavsim::nn
