/*
 * squall from C++: a 3-degree approach at 100 Hz through the atmosphere of a scenario file,
 * printing the wind and the F-factor once a second.
 *
 * Build and run from the repository root (see README.md, "Use squall from C/C++"):
 *   cargo build --release -p squall-ffi
 *   g++ -std=c++17 -Wall -Wextra -Werror -I crates/squall-ffi/include examples/c/step.cpp \
 *       -L target/release -Wl,-rpath,"$PWD/target/release" -lsquall_ffi -o target/step
 *   target/step scenarios/downburst-sr1.toml
 */

#include "squall.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace {

// The handle owned by a unique_ptr: freed on every path out of main.
struct AtmosphereDeleter {
    void operator()(SquallAtmosphere *atm) const noexcept { squall_atmosphere_free(atm); }
};
using Atmosphere = std::unique_ptr<SquallAtmosphere, AtmosphereDeleter>;

bool read_file(const char *path, std::string &text) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return false;
    }
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
    return true;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s SCENARIO.toml\n", argv[0]);
        return 2;
    }
    std::string text;
    if (!read_file(argv[1], text)) {
        std::fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    char error[512] = {};
    Atmosphere atm(squall_atmosphere_new(text.c_str(), 1, error, sizeof error));
    if (!atm) {
        std::fprintf(stderr, "squall %s: %s\n", squall_version(), error);
        return 1;
    }

    const double pi = 3.14159265358979323846;
    const double gamma_rad = 3.0 * pi / 180.0;
    const double v_m_s = 77.0;
    const double x0_m = -6000.0;
    const double h0_m = -x0_m * std::tan(gamma_rad);
    const double dt_s = 0.01;
    std::printf("t_s,height_m,wind_north_m_s,wind_down_m_s,f_factor\n");
    for (int i = 0; i <= 6000; ++i) {
        const double t_s = i * dt_s;
        const double height_m = h0_m - v_m_s * std::sin(gamma_rad) * t_s;
        if (height_m < 0.0) {
            break;
        }
        SquallKinematics kin{};
        kin.t_s = t_s;
        kin.position_ned_m[0] = x0_m + v_m_s * std::cos(gamma_rad) * t_s;
        kin.position_ned_m[2] = -height_m;
        kin.velocity_ned_m_s[0] = v_m_s * std::cos(gamma_rad);
        kin.velocity_ned_m_s[2] = v_m_s * std::sin(gamma_rad);
        SquallDisturbance d{};
        const int status = squall_atmosphere_step(atm.get(), &kin, i == 0 ? 0.0 : dt_s, &d);
        if (status != SQUALL_STATUS_OK) {
            std::fprintf(stderr, "step at t = %g s: %s: %s\n", t_s, squall_error_message(status),
                         squall_atmosphere_last_error(atm.get()));
            return 1;
        }
        if (i % 100 == 0) {
            std::printf("%g,%.3f,%.4f,%.4f,%.4f\n", t_s, height_m, d.wind_ned_m_s[0], d.wind_ned_m_s[2], d.f_factor);
        }
    }
    return 0;
}
