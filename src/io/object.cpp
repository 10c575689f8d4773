#include "liotrack/io/object.hpp"

#include <array>
#include <utility>

namespace liotrack {

namespace {
constexpr std::array<std::pair<ObjectClass, std::string_view>, 13> kNames{{
    {ObjectClass::Unknown, "Unknown"},
    {ObjectClass::Car, "Car"},
    {ObjectClass::Van, "Van"},
    {ObjectClass::Truck, "Truck"},
    {ObjectClass::Pedestrian, "Pedestrian"},
    {ObjectClass::PersonSitting, "Person_sitting"},
    {ObjectClass::Cyclist, "Cyclist"},
    {ObjectClass::Tram, "Tram"},
    {ObjectClass::Misc, "Misc"},
    {ObjectClass::DontCare, "DontCare"},
    {ObjectClass::Boat, "Boat"},
    {ObjectClass::Buoy, "Buoy"},
    {ObjectClass::Person, "Person"},
}};
}  // namespace

std::string_view to_string(ObjectClass c) {
  for (const auto& [cls, name] : kNames) {
    if (cls == c) return name;
  }
  return "Unknown";
}

std::optional<ObjectClass> class_from_string(std::string_view name) {
  for (const auto& [cls, n] : kNames) {
    if (n == name) return cls;
  }
  return std::nullopt;
}

}  // namespace liotrack
