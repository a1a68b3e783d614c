// wsr-aoa-engine: answers bearing requests for this robot from the pairing-service's link windows.
#include "aoa_engine_app.hpp"
#include "wsr/service/service_main.hpp"

int main(int argc, char** argv) {
  wsr::service::KeepHeapWarm(std::size_t{8} << 20);  // the largest dynamic footprint measured: 7 MB
  return wsr::service::RunService(argc, argv, "aoa-engine", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::aoa_engine::AoaEngineApp>(context);
  });
}
