// One message per bad setting, shared by the QP solvers' Validate() functions:
// "<field> must be <range>, got <value>".
#pragma once

#include <string>
#include <vector>

#include "service/qp/qp_types.h"

namespace quadmpc::qp {

/// Appends "<field> must be <range>, got <value>" to *errors.
void AddSettingError(const char* field, const char* range, double value,
                     std::vector<std::string>* errors);

/// Checks eps_abs > 0, eps_rel >= 0, max_iterations >= 1 (field names without prefix).
void ValidateCommonSettings(const CommonSettings& common, std::vector<std::string>* errors);

}  // namespace quadmpc::qp
