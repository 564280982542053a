// Rewrites of a Graph that change how a pass runs, never what it computes.
#pragma once

#include <functional>
#include <set>
#include <string>

#include "host/model/graph.h"

namespace banet::model {

// Which inverted-residual expansions run fused into their depthwise conv
// (ops::ExpandDepthwise), so their expanded tensor is never stored. The fused kernel
// recomputes expanded pixels under overlapping windows (3·SPAN/TW per output, against
// stride² stored): measured in docs/fusion.md, which is where the default comes from.
enum class ExpandFusion {
  kNone,     // every layer as the architecture lists it
  kAuto,     // where fusion measured faster: stride 2 from at most kAutoMaxInputChannels
  kStrided,  // the stride-2 blocks, whose expanded tensor is 4× the block's output
  kAll,      // every expansion followed by a depthwise conv
};
// Above this many input channels the fused kernel's recomputed expansion cost more than the
// stored tensor saved (docs/fusion.md: 1.3-1.5× slower from 64 channels, faster up to 32).
constexpr int kAutoMaxInputChannels = 32;

const char* expandFusionName(ExpandFusion fusion);  // "none", "auto", "strided", "all"
// The fusion of that name; false for another name.
bool expandFusionFromName(const std::string& name, ExpandFusion* fusion);

// Replaces each kPointwise layer whose output only the next layer reads, a kDepthwise conv
// (no residual or channel offset on the expansion), by one kExpandDepthwise layer named as
// the depthwise conv, and removes the expanded tensor from graph.tensors. Tensors named in
// `keep` are never fused away. Returns how many pairs were fused.
int fuseExpansions(Graph& graph, ExpandFusion fusion, const std::set<std::string>& keep);

// Which depthwise conv + projection pairs fuseProjections fuses: the caller's rule (the
// network's is ops::depthwiseProjectPays, which asks the device).
using ProjectionChoice =
    std::function<bool(const LayerSpec& depthwise, const LayerSpec& projection)>;

// Replaces each kDepthwise conv whose output only the next layer reads, a kPointwise
// projection (no residual or channel offset on the depthwise conv; 2-D tensors), that
// `chosen` accepts by one kDepthwiseProject layer named as the projection
// (ops::DepthwiseProject), and removes the depthwise output from graph.tensors. Run after
// fuseExpansions: a depthwise conv already fused with its expansion stays as it is. Tensors
// named in `keep` are never fused away. Returns how many pairs were fused.
int fuseProjections(Graph& graph, const std::set<std::string>& keep,
                    const ProjectionChoice& chosen);

// Replaces the k4 kDeconv to the 9 upsampling logits and the kUpsample that reads them, when
// nothing else reads the logits and `keep` does not name them, by one kDeconvUpsample layer
// named as the deconv (ops::DeconvContextUpsample), and removes the logits from
// graph.tensors: the 9-channel full-resolution tensor is never stored. Returns the number
// of pairs fused (0 or 1 for BANet's graphs).
int fuseUpsamplingHead(Graph& graph, const std::set<std::string>& keep);

}  // namespace banet::model
