// The plants built into seedbed. A new plant adds one line here (and its sources to
// plants/CMakeLists.txt).
#include "experiments/control/plant.h"
#include "experiments/plants/dem_plant.h"
#include "experiments/plants/surrogate_plant.h"

namespace seedbed::experiments {

void RegisterBuiltinPlants(PlantRegistry& registry) {
  registry.Add("dem", &MakeDemPlant);
  registry.Add("surrogate", &MakeSurrogatePlant);
}

}  // namespace seedbed::experiments
