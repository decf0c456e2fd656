// Database.synthesize and mogra.Scene: a tactics-board diagram to a multi-character scene, as
// `mogra synth` (synth/synthesis.h), with the players' motions and the ball as numpy arrays.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <glm/vec3.hpp>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/fk.h"
#include "grammars/mg_reader.h"
#include "python/bindings.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "synth/weights_json.h"

namespace mogra::python {
namespace {

struct PyScene {
  std::shared_ptr<const Grammar> grammar;
  std::shared_ptr<SynthesisOutcome> outcome;
};

Diagram LoadDiagram(const py::object& diagram) {
  if (py::isinstance<py::dict>(diagram)) {
    const std::string text = py::module_::import("json").attr("dumps")(diagram).cast<std::string>();
    return Unwrap(ParseDiagram(text, "<dict>"));
  }
  return Unwrap(ReadDiagram(py::str(diagram)));
}

std::shared_ptr<const Grammar> GrammarOf(const py::object& grammar) {
  if (py::isinstance<Grammar>(grammar)) return std::make_shared<Grammar>(grammar.cast<Grammar>());
  const std::string path = grammar.is_none()
                               ? std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg"
                               : std::string(py::str(grammar));
  return std::make_shared<Grammar>(Unwrap(LoadGrammar(path)));
}

py::dict PlayerDict(const PyScene& s, uint32_t c) {
  const SynthesisOutcome& o = *s.outcome;
  const CharacterProblem& p = o.problem.characters[c];
  py::dict out;
  out["id"] = p.id;
  out["team"] = p.team;
  out["role"] = p.role;
  std::vector<std::string> actions;
  for (SymbolId a : o.result.best.characters[c].actions)
    actions.push_back(s.grammar->symbol_name(a));
  out["actions"] = actions;
  const Skeleton& skeleton = o.library.character;
  const Motion& motion = o.motions[c];
  std::vector<float> values(static_cast<size_t>(motion.frame_count()) * skeleton.joint_count() * 3);
  {
    py::gil_scoped_release release;
    ComputeGlobalPoses(skeleton, motion, 0, motion.frame_count(),
                       {reinterpret_cast<glm::vec3*>(values.data()),
                        static_cast<size_t>(motion.frame_count()) * skeleton.joint_count()},
                       {});
  }
  out["positions"] =
      OwnedArray(std::move(values), {static_cast<py::ssize_t>(motion.frame_count()),
                                     static_cast<py::ssize_t>(skeleton.joint_count()), 3});
  return out;
}

}  // namespace

void BindSynthesis(py::module_& m, DatabaseClass& database) {
  py::class_<PyScene>(m, "Scene",
                      "A synthesised scene: every player's actions and motion, the ball, and the "
                      "report; save() writes what `mogra synth` writes.")
      .def_property_readonly("frames", [](const PyScene& s) { return s.outcome->scene_frames; })
      .def_property_readonly(
          "frame_time", [](const PyScene& s) { return s.outcome->library.frame_time; },
          "Seconds per frame (the clip library's rate).")
      .def_property_readonly(
          "joint_names",
          [](const PyScene& s) {
            std::vector<std::string> names;
            const Skeleton& k = s.outcome->library.character;
            for (uint32_t j = 0; j < k.joint_count(); ++j) names.push_back(k.name(j));
            return names;
          },
          "The character's joints (every player has this skeleton).")
      .def_property_readonly(
          "players",
          [](const PyScene& s) {
            py::list out;
            for (uint32_t c = 0; c < s.outcome->problem.characters.size(); ++c)
              out.append(PlayerDict(s, c));
            return out;
          },
          "One dict per player: id, team, role, actions (the action string), positions "
          "(frames x joints x 3, metres).")
      .def_property_readonly(
          "ball",
          [](const PyScene& s) {
            const BallTrack& b = s.outcome->ball;
            std::vector<float> values;
            values.reserve(b.position.size() * 3);
            for (const glm::vec3& p : b.position) values.insert(values.end(), {p.x, p.y, p.z});
            py::dict out;
            out["positions"] =
                OwnedArray(std::move(values), {static_cast<py::ssize_t>(b.position.size()), 3});
            out["holder"] =
                py::array_t<int32_t>(static_cast<py::ssize_t>(b.holder.size()), b.holder.data());
            return out;
          },
          "The ball: positions (frames x 3, metres) and holder (player index per frame, -1 in "
          "flight).")
      .def_property_readonly(
          "report",
          [](const PyScene& s) {
            std::string text = Unwrap(SynthesisFileBytes("report.json", *s.grammar, *s.outcome));
            return ToPython(nlohmann::json::parse(text));
          },
          "report.json as a dict (docs/synthesis.md).")
      .def_property_readonly(
          "plausible", [](const PyScene& s) { return s.outcome->result.plausible_seconds >= 0; },
          "Whether the sampler reached the plausibility thresholds (until_plausible=True).")
      .def(
          "file",
          [](const PyScene& s, const std::string& name) {
            return py::bytes(Unwrap(SynthesisFileBytes(name, *s.grammar, *s.outcome)));
          },
          py::arg("name"),
          "One output file's bytes (scene.glb, A1.bvh, report.json, court.svg, state.json).")
      .def_property_readonly(
          "files", [](const PyScene& s) { return SynthesisFileNames(*s.outcome); },
          "The names save() writes.")
      .def(
          "save",
          [](const PyScene& s, const std::filesystem::path& directory) {
            Status written;
            {
              py::gil_scoped_release release;
              written = CheckSynthesisOutputDirectory(directory.string());
              if (written.ok())
                written = WriteSynthesis(directory.string(), *s.grammar, *s.outcome);
            }
            Check(written);
          },
          py::arg("directory"),
          "Writes scene.glb, one BVH per player, report.json, court.svg and state.json, as "
          "`mogra synth -o DIR`; the directory appears whole or not at all.")
      .def("__repr__", [](const PyScene& s) {
        return "<mogra.Scene '" + s.outcome->problem.name + "' " +
               std::to_string(s.outcome->problem.characters.size()) + " players, " +
               std::to_string(s.outcome->scene_frames) + " frames>";
      });

  database.def(
      "synthesize",
      [](PyDatabase& d, const py::object& diagram, const py::object& grammar, uint64_t seed,
         uint32_t chains, double time_limit, uint32_t iterations, bool until_plausible,
         const std::string& character_take, bool lock_feet,
         const std::filesystem::path& from_directory, const std::filesystem::path& weights) {
        PyScene scene{GrammarOf(grammar), nullptr};
        const Diagram parsed = LoadDiagram(diagram);
        SynthesisProblem problem = Unwrap(CompileDiagram(parsed, *scene.grammar));
        SynthesisRunOptions options;
        if (!weights.empty()) Check(ReadSynthesisWeights(weights.string(), options.weights));
        options.sampler.seed = seed;
        options.sampler.chains = chains;
        options.sampler.outer_iterations = iterations;
        options.sampler.time_limit_s = time_limit;
        if (until_plausible) options.sampler.StopWhenPlausible();
        options.library.character_take = character_take;
        options.from_directory = from_directory.string();
        options.lock_feet = lock_feet;
        SynthesisOutcome outcome = WithDatabase(*d.db, [&](Library& library) {
          return RunSynthesis(library, *scene.grammar, problem, options);
        });
        outcome.diagram_marks = DiagramMarks(parsed);
        scene.outcome = std::make_shared<SynthesisOutcome>(std::move(outcome));
        return scene;
      },
      py::arg("diagram"), py::kw_only(), py::arg("grammar") = py::none(), py::arg("seed") = 1,
      py::arg("chains") = 2, py::arg("time_limit") = 10.0, py::arg("iterations") = 20000,
      py::arg("until_plausible") = false, py::arg("character_take") = kDefaultCharacterTake,
      py::arg("lock_feet") = true, py::arg("from_directory") = "", py::arg("weights") = "",
      "Synthesises a diagram (a path to its JSON, or the diagram as a dict) on this database's "
      "confirmed clips, as `mogra synth` with the same options (grammar: a Grammar or a .mg "
      "path, default the source tree's grammars/basketball.mg). The GIL is released while "
      "the sampler runs.");
}

}  // namespace mogra::python
