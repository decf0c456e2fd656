// Label tracks and the agreement of two of them: GET /api/tracks, GET /api/agreement
// (db/track_agreement.h computes; this parses the query and sends TrackAgreementJson).
#include <string>

#include "annotate/server/server_impl.h"
#include "db/track_agreement.h"

namespace mogra {

using namespace annotate_http;

void AnnotateServer::Impl::AgreementRoutes() {
  http.Get("/api/tracks", [this](const httplib::Request&, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto tracks = ListTracks(library);
      if (!tracks) return FromError(tracks.error());
      return TracksJson(*tracks);
    });
  });
  // ?who=A&who=B[&take=N…][&tolerance=F][&min_frames=F][&confirmed=1]
  http.Get("/api/agreement", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      if (req.get_param_value_count("who") != 2) {
        return HttpError{400,
                         "agreement compares two tracks: ?who=A&who=B ('default' is the "
                         "default track; GET /api/tracks lists them)"};
      }
      TrackAgreementQuery query;
      for (size_t i = 0; i < 2; ++i) {
        auto track = ParseTrack(req.get_param_value("who", i));
        if (!track) return HttpError{400, "who: " + track.error().message};
        (i == 0 ? query.track_a : query.track_b) = *track;
      }
      for (size_t i = 0; i < req.get_param_value_count("take"); ++i) {
        auto take = ParseTakeRef(req.get_param_value("take", i));
        if (!take) return HttpError{400, "take must be a take reference (take:N or N)"};
        query.takes.push_back(*take);
      }
      for (const auto& [name, out] :
           {std::pair{"tolerance", &query.options.boundary_tolerance},
            std::pair{"min_frames", &query.options.min_disagreement_frames}}) {
        if (!req.has_param(name)) continue;
        auto value = ParseInt(req.get_param_value(name));
        if (!value || *value < 0 || *value > 1000000 || (*value == 0 && name[0] == 'm')) {
          return HttpError{400, std::string(name) + " must be a whole number of frames" +
                                    (name[0] == 'm' ? " (at least 1)" : "")};
        }
        *out = static_cast<uint32_t>(*value);
      }
      query.confirmed_only = req.has_param("confirmed") && req.get_param_value("confirmed") != "0";
      auto agreement = CompareTracks(library, query);
      if (!agreement) return FromError(agreement.error());
      return TrackAgreementJson(*agreement);
    });
  });
}

}  // namespace mogra
