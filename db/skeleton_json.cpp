#include "db/skeleton_json.h"

#include <nlohmann/json.hpp>

#include "core/json_nesting.h"

namespace mogra {

std::string SkeletonToJson(const Skeleton& skeleton) {
  nlohmann::json joints = nlohmann::json::array();
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    nlohmann::json channels = nlohmann::json::array();
    for (ChannelType type : skeleton.channel_types(j)) channels.push_back(ChannelTypeName(type));
    const glm::vec3& o = skeleton.offset(j);
    joints.push_back({{"name", skeleton.name(j)},
                      {"parent", skeleton.parent(j)},
                      {"offset", {o.x, o.y, o.z}},
                      {"channels", std::move(channels)}});
  }
  nlohmann::json sites = nlohmann::json::array();
  for (const EndSite& site : skeleton.end_sites()) {
    sites.push_back(
        {{"parent", site.parent}, {"offset", {site.offset.x, site.offset.y, site.offset.z}}});
  }
  return nlohmann::json{{"joints", std::move(joints)}, {"end_sites", std::move(sites)}}.dump();
}

Result<Skeleton> SkeletonFromJson(const std::string& json) {
  MOGRA_TRY(CheckJsonNesting(json, "skeleton definition"));
  try {
    const nlohmann::json doc = nlohmann::json::parse(json);
    RawSkeleton raw;
    for (const auto& joint : doc.at("joints")) {
      RawJoint& out = raw.joints.emplace_back();
      out.name = joint.at("name").get<std::string>();
      out.parent = joint.at("parent").get<int32_t>();
      const auto& o = joint.at("offset");
      // Offsets were floats: going through float keeps them bit-exact.
      out.offset = glm::dvec3(o.at(0).get<float>(), o.at(1).get<float>(), o.at(2).get<float>());
      for (const auto& name : joint.at("channels")) {
        const auto type = ParseChannelType(name.get<std::string>());
        if (!type) return MakeError(ErrorCode::kCorrupt, "unknown channel in stored skeleton");
        out.channels.push_back(*type);
      }
    }
    for (const auto& site : doc.at("end_sites")) {
      const size_t parent = site.at("parent").get<size_t>();
      if (parent >= raw.joints.size())
        return MakeError(ErrorCode::kCorrupt, "end site parent out of range");
      const auto& o = site.at("offset");
      raw.joints[parent].end_sites.emplace_back(o.at(0).get<float>(), o.at(1).get<float>(),
                                                o.at(2).get<float>());
    }
    return Skeleton::Build(raw, 1.0);
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kCorrupt,
                     std::string("stored skeleton is not valid JSON: ") + e.what());
  }
}

}  // namespace mogra
