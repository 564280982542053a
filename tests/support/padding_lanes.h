// Raw access to a tensor's blocked storage, padding lanes included, for tests that check
// a kernel writes every value and keeps the padding lanes zero (download() drops them).
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "host/runtime/runtime.h"
#include "host/tensor/tensor.h"

namespace banet::test {

// The storage as fp32 in [C/cb][H][W][cb] order.
std::vector<float> downloadRaw(runtime::Runtime& rt, const DeviceTensor& tensor);
// Sets every storage byte (padding lanes too) to `byte`: a value or lane a kernel fails to
// write keeps that garbage (0x7f: 3.4e38 in fp32, NaN in fp16).
void fillRawBytes(runtime::Runtime& rt, const DeviceTensor& tensor, unsigned char byte = 0x7f);
// Success iff every padding lane (channel >= C) of `raw` is exactly zero.
::testing::AssertionResult paddingLanesZero(const std::vector<float>& raw,
                                            const DeviceTensor& tensor);

}  // namespace banet::test
