// Kubernetes label values: at most 63 characters of [A-Za-z0-9._-], beginning and ending with an
// alphanumeric (or empty). The sidecar refuses a label that breaks these, so howl's labels are
// made to fit before they are sent.
#pragma once

#include <string>

namespace howl {

constexpr size_t kMaxLabelValueLength = 63;

bool ValidLabelValue(const std::string& value);

// Each run of other bytes becomes one '-', then the ends are trimmed to alphanumerics and the
// result cut to 63 characters: "My Level (v2)" -> "My-Level-v2". Always valid; may be empty.
std::string SanitizeLabelValue(const std::string& text);

}  // namespace howl
