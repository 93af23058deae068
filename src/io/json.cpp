#include "io/json.h"

namespace solidkit::io {

Json toJson(Vec3 v) { return Json::array({v.x, v.y, v.z}); }

Json toJson(const Mat3& m) {
    Json rows = Json::array();
    for (int r = 0; r < 3; ++r) rows.push_back(Json::array({m[r][0], m[r][1], m[r][2]}));
    return rows;
}

Json toJson(Quat q) { return Json::array({q.x, q.y, q.z, q.w}); }

Json toJson(const Aabb& box) {
    if (box.empty()) return Json{{"min", nullptr}, {"max", nullptr}, {"size", nullptr}, {"diagonal", 0.0}};
    return Json{{"min", toJson(box.lo)}, {"max", toJson(box.hi)}, {"size", toJson(box.extent())}, {"diagonal", box.diagonal()}};
}

std::string dumpJson(const Json& value) {
    // note: error_handler::replace keeps invalid UTF-8 in names (from files) from throwing.
    return value.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string dumpJsonLine(const Json& value) { return value.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n"; }

}  // namespace solidkit::io
