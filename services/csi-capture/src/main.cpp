// wsr-csi-capture: publishes this robot's CSI frames (rt/wsr/<robot>/csi) from the configured source.
#include "csi_capture_app.hpp"
#include "wsr/service/service_main.hpp"

int main(int argc, char** argv) {
  return wsr::service::RunService(argc, argv, "csi-capture", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::csi_capture::CsiCaptureApp>(context);
  });
}
