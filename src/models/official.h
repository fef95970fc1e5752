#pragma once
// Importing the official GAMMA checkpoints (`*.ckp`, `torch.save` of a dict holding
// `model_state_dict`; repository yz-cnsdqz/GAMMA-release) into gamma checkpoints that every
// command loads as it loads its own. The architecture comes from the official cfg YAML
// (`modelconfig` of MPVAE_{1,2}frame_v4, MoshRegressor_v3_{male,female}, MPVAEPolicy_v0);
// every official parameter maps to exactly one of ours by the table of
// officialParameterTable() (docs/official-models.md lists it for the official widths).
#include <cstdint>
#include <string>
#include <vector>

namespace gm {

// Which network a checkpoint holds, with the cfg file it is built from by default.
enum class OfficialRole { Predictor1f, Predictor2f, RegressorMale, RegressorFemale, Policy };
const char* roleName(OfficialRole r);        // predictor_1f, ..., policy (our file stem)
const char* defaultCfgName(OfficialRole r);  // MPVAE_1frame_v4, ..., MPVAEPolicy_v0

struct ParameterRow {
  std::string official;  // e.g. "pnet.layers.3.layers.1.weight"
  std::string ours;      // e.g. "blocks.7.weight"
  std::vector<int64_t> shape;
};

// Every parameter of the network the cfg describes, official name beside ours, in our
// module's order. ConfigError naming the cfg file and key when the cfg is missing a key or
// asks for a variant gamma does not implement (e.g. use_cont: false, another body_repr).
std::vector<ParameterRow> officialParameterTable(OfficialRole role, const std::string& cfg_path);

// The tables of all five networks as Markdown (one section per network, the cfg files of
// `cfg_dir` named by defaultCfgName), as docs/official-models.md holds them.
std::string officialParameterMarkdown(const std::string& cfg_dir);

struct ImportedNetwork {
  OfficialRole role;
  std::string source;  // the .ckp
  std::string cfg;     // the cfg YAML
  std::string out;     // the gamma checkpoint written
  int64_t parameters = 0;
  int epoch = 0;       // the official `epoch`, 0 if the file has none
  bool combo = false;  // the file was a GAMMAPrimitiveCombo (predictor.* / regressor.*)
};

// Reads `ckp` (a torch.save zip file), checks that its model_state_dict holds exactly the
// table's parameters with their shapes (a combo checkpoint's predictor.* or regressor.*
// part), and writes a gamma checkpoint to `out` (atomically). IoError / ConfigError naming
// the file and the key otherwise.
ImportedNetwork importOfficialCheckpoint(OfficialRole role, const std::string& ckp,
                                         const std::string& cfg_path, const std::string& out);

}  // namespace gm
