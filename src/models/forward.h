#pragma once
// One network of a checkpoint run on given inputs (`gamma models forward`), so that anyone
// can compare a port with its original number for number. Arrays are float32, batch first:
//   predictor  in:  x [B,t_his,D], z [B,Z] (optional goal [B,t_his,D] for g-CVAE),
//                   optional y_future [B,t_pred,D]
//              out: y [B,t_pred,D] (the decoder from x and z); mu, logvar [B,Z] (the
//                   encoder of x and y_future, when given)
//   regressor  in:  markers [N,D] or [N,K,3], betas [N,num_betas]
//              out: params [N,93] (transl, axis-angle global orient and body pose, hand PCA)
//   policy     in:  states [N,t,2D]
//              out: mu, logvar [N,Z] (logvar as the network computes it, before the clamp),
//                   logvar_clamped [N,Z], value [N]
// Keys other than these are ignored, so one file may hold inputs and expected outputs.
#include <map>
#include <string>

#include "core/npy.h"

namespace gm {

struct ForwardResult {
  std::string kind;  // predictor | regressor | policy
  std::map<std::string, NpyArray> outputs;
};

// IoError / ConfigError naming the checkpoint or the input key (missing, wrong rank or size).
ForwardResult runForward(const std::string& checkpoint, const std::map<std::string, NpyArray>& in,
                         const std::string& input_name);

}  // namespace gm
