#ifndef RLFJ_VERIFY_H_
#define RLFJ_VERIFY_H_

// Public entry header: numerical checks of a generated model (Properties
// 1-5) and of its generated controllers' identities.
#include "rlfj/robot.h"
#include "verify/check_result.h"       // VerifyReport, FormatReport
#include "verify/controller_checks.h"  // VerifyController
#include "verify/model_checks.h"       // VerifyModel

#endif  // RLFJ_VERIFY_H_
