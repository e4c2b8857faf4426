#include "sensor_models/ray_query.h"

namespace galio {

const char* MaterialName(Material m) {
  switch (m) {
    case Material::kAsphalt: return "asphalt";
    case Material::kConcrete: return "concrete";
    case Material::kMetal: return "metal";
    case Material::kGlass: return "glass";
    case Material::kFoliage: return "foliage";
    case Material::kBark: return "bark";
    case Material::kWater: return "water";
    case Material::kVehicle: return "vehicle";
    case Material::kPaint: return "paint";
    case Material::kRetroReflector: return "retroreflector";
    case Material::kCount: break;
  }
  return "unknown";
}

}  // namespace galio
