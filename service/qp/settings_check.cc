#include "service/qp/settings_check.h"

#include <sstream>

namespace quadmpc::qp {

void AddSettingError(const char* field, const char* range, double value,
                     std::vector<std::string>* errors) {
  std::ostringstream msg;
  msg << field << " must be " << range << ", got " << value;
  errors->push_back(msg.str());
}

void ValidateCommonSettings(const CommonSettings& common, std::vector<std::string>* errors) {
  if (!(common.eps_abs > 0)) AddSettingError("eps_abs", "> 0", common.eps_abs, errors);
  if (!(common.eps_rel >= 0)) AddSettingError("eps_rel", ">= 0", common.eps_rel, errors);
  if (common.max_iterations < 1) {
    AddSettingError("max_iterations", ">= 1", common.max_iterations, errors);
  }
}

}  // namespace quadmpc::qp
