// wsr-aoa-engine: answers bearing requests for this robot from the pairing-service's link windows.
#include "aoa_engine_app.hpp"
#include "wsr/service/service_main.hpp"

int main(int argc, char** argv) {
  return wsr::service::RunService(argc, argv, "aoa-engine", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::engine::AoaEngineApp>(context);
  });
}
