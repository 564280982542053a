// A check both networks' graph tests share: the optional outputs (Graph::optional_outputs)
// are what the executor (host/model/network.cpp) assumes of them.
#pragma once

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "host/model/graph.h"

namespace banet::model {

// The confidence (written on request, a second output of the regression) and the attention
// map (written every pass): each a one-channel 2-D tensor at 1/4 resolution, which the
// executor upsamples ×4 right after the one layer that writes it.
inline void expectOptionalOutputsAsTheExecutorAssumes(const Graph& g) {
  std::set<std::string> names;
  for (const Graph::OptionalOutput& o : g.optional_outputs) {
    SCOPED_TRACE(o.name);
    names.insert(o.name);
    const TensorSpec& t = g.tensor(o.tensor);
    EXPECT_EQ(t.channels, 1);
    EXPECT_EQ(t.depth, 1);
    EXPECT_EQ(t.scale, 4);
    int writers = 0;
    for (const LayerSpec& l : g.layers)
      for (const std::string& out : l.outputs) writers += out == o.tensor;
    EXPECT_EQ(writers, 1);
    EXPECT_EQ(o.on_request, o.name == "confidence");
  }
  EXPECT_EQ(names, (std::set<std::string>{"confidence", "attention"}));
}

}  // namespace banet::model
