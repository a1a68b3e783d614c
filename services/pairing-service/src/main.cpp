// wsr-pairing-service: joins forward and reverse CSI by packet id into motion windows for the aoa-engine.
#include "pairing_app.hpp"
#include "wsr/service/service_main.hpp"

int main(int argc, char** argv) {
  wsr::service::KeepHeapWarm(std::size_t{12} << 20);  // the largest dynamic footprint measured: 9 MB
  return wsr::service::RunService(argc, argv, "pairing-service", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::pairing_service::PairingApp>(context);
  });
}
