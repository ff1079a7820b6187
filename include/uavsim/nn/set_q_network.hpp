#pragma once
// A permutation-invariant set Q-network: it scores every item of a set (the waiting nodes of a state)
// from the item's own features and a summary of the whole set, with the same weights for every item, so
// one network serves any set size and any order of the items (Zaheer et al., "Deep Sets", NIPS 2017,
// with a per-item scorer as in pointer-style action scoring). The equations are at the top of
// src/nn/set_q_network.cpp.
//
// The parameters are one flat vector of named row-major blocks (the layout of PyTorch's nn.Linear
// weights: out x in), so that copying, Polyak averaging and saving are operations on one array.
//
// Evaluation runs on a range of sets of a SetBatch and keeps what the backward pass needs in a SetQTape;
// SetQBatchRunner (batch_runner.hpp) runs whole batches in fixed chunks on a WorkerPool.

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/nn/set_batch.hpp"

#pragma GCC visibility push(default)

namespace uavsim::nn {

/// How the items see each other before they are pooled.
enum class Architecture {
  pooled,     ///< none: the per-item encoder, then mean and max pooling (the default)
  attention,  ///< one residual single-head self-attention layer over the set's items after the encoder
};

/// "pooled" or "attention".
std::string_view to_string(Architecture architecture);
/// The architecture named `name`; throws InputError naming the valid ones.
Architecture architecture_from_string(std::string_view name);

/// The hyper-parameters of a SetQNetwork: its input sizes, its layer widths and its architecture.
struct SetQConfig {
  int item_features = 0;    ///< F, features of one item (>= 1)
  int global_features = 0;  ///< G, features of the whole state (>= 0)
  int encoder_width = 64;   ///< H, width of the per-item encoder (and of the attention layer)
  int context_width = 64;   ///< C, width of the set's context vector
  int scorer_width = 64;    ///< S, width of the per-item scorer's hidden layers
  Architecture architecture = Architecture::pooled;  ///< pooled or attention

  /// Throws InputError naming the first field out of its range (widths 1 .. 4096, F 1 .. 4096, G 0 .. 4096).
  void validate() const;
  /// Field-wise equality.
  bool operator==(const SetQConfig&) const = default;
};

/// One named parameter block of the flat vector: a row-major rows x cols matrix starting at `offset`.
struct ParameterBlock {
  std::string name;        ///< "encoder.1.weight", ..., as parameter_layout() lists them
  int rows = 0;            ///< output size for a weight, the bias length for a bias
  int cols = 0;            ///< input size for a weight, 1 for a bias
  std::size_t offset = 0;  ///< index of the block's first value in the flat vector
  /// rows * cols.
  std::size_t size() const { return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols); }
};

/// The blocks of a network of `config`, in the order of the flat vector, with no gap between them:
///   encoder.1.weight H x F, encoder.1.bias H, encoder.2.weight H x H, encoder.2.bias H,
///   [attention: attention.qkv.weight 3H x H (rows W_q, then W_k, then W_v), attention.out.weight H x H,]
///   context.weight C x (2H + G) (columns: mean, max, globals), context.bias C,
///   scorer.1.weight S x (H + C) (columns: the item's h, then the context c), scorer.1.bias S,
///   scorer.2.weight S x S, scorer.2.bias S, scorer.out.weight 1 x S, scorer.out.bias 1.
std::vector<ParameterBlock> parameter_layout(const SetQConfig& config);
/// The number of parameters of a network of `config` (the size of its flat vector).
std::size_t parameter_count(const SetQConfig& config);

/// The cache sizes, in bytes, that Eigen's matrix products block for (L1, L2, L3), whatever the CPU's.
/// Eigen reads them from the CPU and blocks the depth of a product by them, so on a CPU with other caches
/// the same product sums in another order and training drifts apart from the first update on; pinned, the
/// same seed gives the same model on any x86-64 machine with the same build (docs/nn.md). The L1 is the
/// one that sets the order of this library's products: 48 KiB, that of the machine where the shipped
/// model was trained (with it, scripts/train-ddqn-model reproduces that model on a 32 KiB machine).
inline constexpr std::array<long, 3> kGemmBlockingCacheBytes{49152, 524288, 268435456};
/// Sets the blocking cache sizes of this library's Eigen to kGemmBlockingCacheBytes. Every network's
/// constructor calls it, so that no product of the library runs before it. (The library's copy of Eigen is
/// its own: code outside it that sets Eigen's cache sizes does not change the library's, nor the reverse.)
void pin_gemm_blocking();
/// Sets them to other values, in bytes (a study of blocking, or a test): products then sum in the order
/// of those caches until the next network is built.
void set_gemm_blocking(long l1_bytes, long l2_bytes, long l3_bytes);
/// The library's blocking cache sizes now, in bytes: L1, L2, L3.
std::array<long, 3> gemm_blocking();

template <typename Scalar>
class SetQNetwork;

/// What a forward pass over a range of sets keeps for the backward pass, and its scratch memory. Reused
/// from call to call: once it has seen the largest range, a pass allocates nothing. One tape per
/// concurrent pass; it refers to the batch it was run on, which must outlive the backward pass.
template <typename Scalar>
class SetQTape {
 public:
  /// An empty tape.
  SetQTape();
  /// Frees the tape's memory.
  ~SetQTape();
  /// Moves the memory.
  SetQTape(SetQTape&&) noexcept;
  /// Moves the memory.
  SetQTape& operator=(SetQTape&&) noexcept;
  SetQTape(const SetQTape&) = delete;             ///< not copyable: scratch of one pass
  SetQTape& operator=(const SetQTape&) = delete;  ///< not copyable

 private:
  friend class SetQNetwork<Scalar>;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The set Q-network: one Q-value per item of a set, from the item's features and the set's summary.
/// Scalar is float (training, acting) or double (finite-difference checks).
template <typename Scalar>
class SetQNetwork {
 public:
  using Config = SetQConfig;  ///< the hyper-parameters

  /// A network of `config` with every parameter zero; throws InputError on a bad config.
  explicit SetQNetwork(const Config& config);
  /// A network of `config` initialised from `rng` (initialise()).
  SetQNetwork(const Config& config, Rng& rng);
  /// A copy of the configuration and the parameters (with scratch memory of its own).
  SetQNetwork(const SetQNetwork& other);
  /// Copies the configuration and the parameters.
  SetQNetwork& operator=(const SetQNetwork& other);
  /// Moves.
  SetQNetwork(SetQNetwork&&) noexcept;
  /// Moves.
  SetQNetwork& operator=(SetQNetwork&&) noexcept;
  /// Frees the scratch memory.
  ~SetQNetwork();

  /// Weights drawn anew from `rng`, biases zero: He-uniform for the layers a ReLU follows (the encoder,
  /// the context, the scorer's hidden layers), Xavier-uniform for the output layer and the attention.
  void initialise(Rng& rng);

  const Config& config() const { return config_; }  ///< as constructed
  std::size_t parameter_count() const { return parameters_.size(); }  ///< the flat vector's size
  /// The named blocks of the flat vector (parameter_layout()).
  const std::vector<ParameterBlock>& parameter_blocks() const { return blocks_; }
  /// The block named `name`; throws std::invalid_argument if there is none.
  const ParameterBlock& block(std::string_view name) const;

  /// Every parameter, in the order of parameter_blocks().
  std::span<const Scalar> parameters() const { return parameters_; }
  /// Every parameter, writable.
  std::span<Scalar> parameters() { return parameters_; }
  /// Replaces every parameter; throws std::invalid_argument unless `values` has parameter_count() values.
  void set_parameters(std::span<const Scalar> values);
  /// This network's parameters := `other`'s (a hard target update); throws std::invalid_argument if the
  /// configurations differ.
  void copy_from(const SetQNetwork& other);
  /// Polyak averaging: this := tau * other + (1 - tau) * this, 0 <= tau <= 1 (a soft target update);
  /// throws std::invalid_argument if the configurations differ or tau is out of range.
  void blend_from(const SetQNetwork& other, Scalar tau);

  /// Q-values of every item of one set, for acting: `items` has one row per item (m >= 1 rows, F
  /// columns), `globals` G values. The span, m values, lives in the network's scratch memory until the
  /// next call: not thread-safe (run one network per acting thread).
  std::span<const Scalar> q_values(ItemsRef<Scalar> items, VectorRef<Scalar> globals);

  /// Forward pass over sets [first, last) of `batch`, the scorer on every item: `q` gets one value per
  /// item of those sets (batch.offsets()[last] - batch.offsets()[first] values), in batch order.
  void forward_all(const SetBatch<Scalar>& batch, int first, int last, SetQTape<Scalar>& tape,
                   std::span<Scalar> q) const;
  /// Forward pass over sets [first, last) of `batch`, the scorer on one item per set only: set b's item
  /// chosen[b - first] (an index within the set); `q` gets last - first values. The encoder and the
  /// context still see every item. An empty set gets Q = 0 (its chosen index is ignored).
  void forward_chosen(const SetBatch<Scalar>& batch, int first, int last, std::span<const int> chosen,
                      SetQTape<Scalar>& tape, std::span<Scalar> q) const;
  /// Backward pass of the last forward_chosen() on `tape`: adds d(sum_b dq[b] q_b)/d(parameters) to
  /// `gradient` (parameter_count() values, the layout of parameters()). dq has one value per set of the
  /// range; an empty set's is ignored. The batch of the forward pass must still be alive and unchanged.
  void backward_chosen(SetQTape<Scalar>& tape, std::span<const Scalar> dq, std::span<Scalar> gradient) const;

 private:
  void forward(const Scalar* items, const int* offsets, const Scalar* globals, int first, int last,
               const int* chosen, SetQTape<Scalar>& tape, Scalar* q) const;
  void check_same_config(const SetQNetwork& other, const char* what) const;

  Config config_;
  std::vector<ParameterBlock> blocks_;
  std::vector<Scalar> parameters_;
  std::unique_ptr<SetQTape<Scalar>> acting_tape_;  // q_values()'s scratch
  std::vector<Scalar> acting_items_;               // q_values()'s copy of strided items
};

extern template class SetQTape<float>;
extern template class SetQTape<double>;
extern template class SetQNetwork<float>;
extern template class SetQNetwork<double>;

}  // namespace uavsim::nn

#pragma GCC visibility pop
