#pragma once
// SUMO's route file for a road and a traffic block: the vehicle types (flow traffic, the
// scenario's listed vehicles, the ego driven from outside, the ego driven by SUMO), the two routes
// and one flow a main lane. The listed vehicles and the ego are not in the file: the World adds
// them after the warm-up.
#include <string>

#include "merge/scenario/traffic.hpp"
#include "merge/sumo/road_network.hpp"

namespace merge::sumo {

inline constexpr const char* kTrafficType = "traffic";     // flow vehicles
inline constexpr const char* kListedType = "listed";       // the scenario's vehicles
inline constexpr const char* kEgoExternalType = "ego";     // driven by the caller (setSpeed)
inline constexpr const char* kEgoSumoType = "ego_sumo";    // SUMO's Krauss + LC2013 drives it

/// The vType element of SUMO for a car-following block (id and attributes, no children).
std::string vtype_xml(const std::string& id, const scenario::CarFollowing& c,
                      const std::string& extra_attributes);

/// The whole route file. Flow vehicles' desired speeds: SUMO speed factors
/// normc(mean, dev, min, max) / target_speed_mps.
std::string routes_xml(const Network& n, const scenario::TrafficSpec& t);

}  // namespace merge::sumo
