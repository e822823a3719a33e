// SPDX-License-Identifier: MIT
// POV-Ray export following docs/design.md section 5, and a process runner with a timeout.
#include "harness/povray/povray.h"

#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/geometry.h"
#include "harness/errors.h"
#include "reference/renderer.h"
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace slr {
namespace {

std::string Num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v == 0 ? 0.0 : v);  // no "-0"
    return buf;
}
std::string Vec(const Vec3& v) { return "<" + Num(v.x) + ", " + Num(v.y) + ", " + Num(v.z) + ">"; }

bool IsGrey(const Vec3& v) { return v.x == v.y && v.y == v.z; }

std::string Finish(const Scene& scene, const Material& m, int channel, const std::string& where) {
    Vec3 ambient;
    for (int c = 0; c < 3; ++c) {
        if (m.kd[c] > 0) {
            ambient[c] = m.ka[c] / m.kd[c];  // POV-Ray's ambient term is pigment * ambient * Ia
        } else if (m.ka[c] > 0) {
            throw InputError(where +
                             ".kd: a zero channel under a non-zero ka cannot be exported to POV-Ray "
                             "(its ambient term is kd * ambient)");
        }
    }
    const double ks = channel < 0 ? m.ks.x : m.ks[channel];
    std::ostringstream f;
    f << "finish { ambient rgb " << Vec(ambient) << " emission 0 diffuse 1 brilliance 1 crand 0 ";
    if (scene.render.specular == SpecularModel::kPhong)
        f << "phong " << Num(ks) << " phong_size " << Num(m.n) << " specular 0";
    else
        f << "phong 0 specular " << Num(ks) << " roughness " << Num(1.0 / m.n);
    f << " metallic 0 reflection 0 }";
    return f.str();
}

// Bounding sphere of the world geometry (for placing parallel lights beyond every object).
void Bounds(const WorldGeometry& world, Vec3& centre, double& radius) {
    Vec3 lo(1e300), hi(-1e300);
    for (const auto& p : world.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (world.positions.empty()) lo = hi = Vec3(0);
    centre = 0.5 * (lo + hi);
    radius = glm::length(hi - lo) / 2;
}

// Whether the camera sees the front of a world triangle (the vertex stage decides the same
// from the snapped screen area; they can differ only for triangles seen edge-on).
bool SeesFront(const CameraTransform& cam, const WorldGeometry::Triangle& t, const WorldGeometry& w) {
    const Vec3 view = cam.perspective ? cam.eye - w.positions[t.v[0]] : -cam.forward;
    return glm::dot(t.faceNormal, view) >= 0;
}

}  // namespace

Vec3 PovParallelLightPosition(const WorldGeometry& world, const LightSample& light) {
    Vec3 centre;
    double radius;
    Bounds(world, centre, radius);
    return centre + light.toLight * (4 * radius + 10);
}

std::vector<std::string> PovIncompatibilities(const Scene& scene) {
    std::vector<std::string> why;
    if (scene.render.interpolation == Interpolation::kScreen && scene.camera.projection == Projection::kPerspective &&
        scene.render.shading != Shading::kFlat)
        why.push_back("render.interpolation: 'screen' under a perspective camera; POV-Ray interpolates in 3-D");
    if (!scene.render.twoSided)
        why.push_back("render.two_sided: false; POV-Ray always lights the side facing the viewer");
    for (const Material& m : scene.materials)
        for (int c = 0; c < 3; ++c)
            if (m.kd[c] == 0 && m.ka[c] > 0) {
                why.push_back("materials." + m.name + ".kd: a zero channel under a non-zero ka has no POV-Ray form");
                break;
            }
    return why;
}

bool NeedsPerChannelRenders(const Scene& scene) {
    if (scene.render.shading == Shading::kGouraud) return false;  // colours are baked in
    for (const Material& m : scene.materials)
        if (!IsGrey(m.ks)) return true;
    return false;
}

std::string ExportPov(const Scene& scene, int channel) {
    const WorldGeometry world = BuildWorldGeometry(scene);
    const CameraTransform cam = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const bool gouraud = scene.render.shading == Shading::kGouraud;
    std::ostringstream pov;
    pov << "// Exported by slr from its own world-space triangles; see docs/design.md section 5 of slr.\n"
        << "#version 3.7;\n"
        // adc_bailout 0: POV-Ray skips a texture whose weight is below adc_bailout (1/255 by
        // default), and Gouraud's vertex textures weigh less than that near a triangle's edge.
        << "global_settings { assumed_gamma 1.0 adc_bailout 0 ambient_light rgb "
        << Vec(gouraud ? Vec3(1) : scene.ambient) << " }\n"
        << "background { rgb " << Vec(scene.background) << " }\n";

    // Camera: explicit vectors, used verbatim by POV-Ray; rays through pixel centres.
    const Camera& c = scene.camera;
    const Vec3 f = glm::normalize(c.target - c.eye);
    const Vec3 s = glm::normalize(glm::cross(f, c.up));
    const Vec3 u = glm::cross(s, f);
    const double aspect = double(scene.width) / scene.height;
    if (c.projection == Projection::kPerspective) {
        const double t = std::tan(glm::radians(c.fovYDeg) / 2);
        pov << "camera { perspective location " << Vec(c.eye) << " direction " << Vec(f) << " right "
            << Vec(s * (2 * t * aspect)) << " up " << Vec(u * (2 * t)) << " }\n";
    } else {
        pov << "camera { orthographic location " << Vec(c.eye) << " direction " << Vec(f) << " right "
            << Vec(s * (c.height * aspect)) << " up " << Vec(u * c.height) << " }\n";
    }

    // Lights: point lights (attenuation 1/(r + l) as colour Ip/(2l), fade_distance l,
    // fade_power 1), parallel lights from beyond every object, area lights as their grids.
    if (!gouraud) {
        for (const LightSample& l : ExpandLights(scene.lights)) {
            if (l.directional) {
                const Vec3 p = PovParallelLightPosition(world, l);
                pov << "light_source { " << Vec(p) << " color rgb " << Vec(l.intensity) << " parallel point_at "
                    << Vec(p - l.toLight) << " }\n";
            } else if (l.attenuation > 0) {
                pov << "light_source { " << Vec(l.position) << " color rgb " << Vec(l.intensity / (2 * l.attenuation))
                    << " fade_distance " << Num(l.attenuation) << " fade_power 1 }\n";
            } else {
                pov << "light_source { " << Vec(l.position) << " color rgb " << Vec(l.intensity) << " }\n";
            }
        }
    }

    // Gouraud: the reference's own vertex colours, front and back lit.
    std::vector<Vec3> front, back;
    if (gouraud) {
        const auto lights = ExpandLights(scene.lights);
        ref::LightVertices(world, ref::MakeShadingContext(scene, cam, lights), &front, &back);
    }

    // One mesh2 per object, world space.
    const bool castShadows = scene.render.shadows.method != ShadowMethod::kNone;
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        std::vector<std::size_t> tris;
        for (std::size_t t = 0; t < world.triangles.size(); ++t)
            if (world.triangles[t].object == int(o)) tris.push_back(t);
        if (tris.empty()) continue;
        const Material& m = scene.materials[std::size_t(scene.objects[o].material)];
        // The object's own vertices, renumbered.
        std::vector<std::uint32_t> local(world.positions.size(), UINT32_MAX), used;
        for (std::size_t t : tris)
            for (auto v : world.triangles[t].v)
                if (local[v] == UINT32_MAX) local[v] = std::uint32_t(used.size()), used.push_back(v);
        pov << "mesh2 {  // objects[" << o << "]\n  vertex_vectors { " << used.size();
        for (auto v : used) pov << ",\n    " << Vec(world.positions[v]);
        pov << " }\n";
        if (scene.render.shading == Shading::kPhong) {
            pov << "  normal_vectors { " << used.size();
            for (auto v : used) pov << ",\n    " << Vec(world.normals[v]);
            pov << " }\n";
        }
        if (gouraud) {
            pov << "  texture_list { " << 2 * used.size();
            for (const auto* colours : {&front, &back})
                for (auto v : used)
                    pov << ",\n    texture { pigment { rgb " << Vec((*colours)[v])
                        << " } finish { ambient 1 diffuse 0 phong 0 specular 0 } }";
            pov << " }\n";
        }
        pov << "  face_indices { " << tris.size();
        for (std::size_t t : tris) {
            const auto& tri = world.triangles[t];
            const std::uint32_t a = local[tri.v[0]], b = local[tri.v[1]], cc = local[tri.v[2]];
            pov << ",\n    <" << a << ", " << b << ", " << cc << ">";
            if (gouraud) {
                const std::size_t side = SeesFront(cam, tri, world) || !scene.render.twoSided ? 0 : used.size();
                pov << ", " << a + side << ", " << b + side << ", " << cc + side;
            }
        }
        pov << " }\n";
        if (!gouraud)
            pov << "  texture { pigment { rgb " << Vec(m.kd) << " } "
                << Finish(scene, m, channel, "materials." + m.name) << " }\n";
        if (!castShadows) pov << "  no_shadow\n";
        pov << "}\n";
    }
    return pov.str();
}

namespace {

// Removes a directory tree when it goes out of scope.
struct TempDir {
    std::filesystem::path path;
    ~TempDir() {
        std::error_code ec;
        if (!path.empty()) std::filesystem::remove_all(path, ec);
    }
};

std::string FirstErrorLine(const std::string& log) {
    std::istringstream in(log);
    std::string line, fallback;
    while (std::getline(in, line)) {
        if (line.find("Parse Error") != std::string::npos || line.find("Error") != std::string::npos) {
            // POV-Ray puts the reason on the line after "Parse Error:" at times; keep both short.
            std::string next;
            if (std::getline(in, next) && !next.empty() && line.find(':') == line.size() - 1) line += " " + next;
            return line.substr(0, 200);
        }
        if (!line.empty()) fallback = line;
    }
    return fallback.substr(0, 200);
}

}  // namespace

RgbImage RunPovRay(const std::string& pov, int width, int height, const PovRunOptions& options) {
    TempDir dir;
    {
        std::string tmpl = (std::filesystem::temp_directory_path() / "slr-povray-XXXXXX").string();
        if (!mkdtemp(tmpl.data()))
            throw InputError(std::string("povray: cannot create a temporary directory: ") + std::strerror(errno));
        dir.path = tmpl;
    }
    {
        std::ofstream out(dir.path / "scene.pov");
        out << pov;
        if (!out) throw InputError("povray: cannot write the scene file");
    }
    const std::string log = (dir.path / "povray.log").string();
    std::vector<std::string> args = {options.executable,
                                     "+Iscene.pov",
                                     "+Oout.png",
                                     "+W" + std::to_string(width),
                                     "+H" + std::to_string(height),
                                     "-D",
                                     "-A",
                                     "+FN16",
                                     "File_Gamma=1.0",
                                     "-GS",
                                     "-GR"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Without HOME, POV-Ray does not look for (and warn about) a user configuration file.
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "HOME=", 5) != 0) envp.push_back(*e);
    envp.push_back(nullptr);

    int execError[2];
    if (pipe2(execError, O_CLOEXEC) != 0) throw InputError("povray: pipe failed");
    const pid_t pid = fork();
    if (pid < 0) throw InputError("povray: fork failed");
    if (pid == 0) {
        setpgid(0, 0);
        if (chdir(dir.path.c_str()) == 0) {
            const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            if (fd >= 0) {
                dup2(fd, 1);
                dup2(fd, 2);
            }
            execvpe(argv[0], argv.data(), envp.data());
        }
        const int err = errno;
        (void)!write(execError[1], &err, sizeof err);
        _exit(127);
    }
    close(execError[1]);
    int err = 0;
    const bool execFailed = read(execError[0], &err, sizeof err) == sizeof err;
    close(execError[0]);
    int status = 0;
    if (execFailed) {
        waitpid(pid, &status, 0);
        if (err == ENOENT)
            throw InputError("povray: '" + options.executable + "' not found (install Debian's povray package)");
        throw InputError("povray: cannot run '" + options.executable + "': " + std::strerror(err));
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.timeoutSeconds);
    for (;;) {
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            kill(-pid, SIGKILL);
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            throw InputError("povray: timed out after " + Num(options.timeoutSeconds) + " s (killed)");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::string logText;
    {
        std::ifstream in(log);
        std::stringstream ss;
        ss << in.rdbuf();
        logText = ss.str();
    }
    if (WIFSIGNALED(status)) throw InputError("povray: crashed (signal " + std::to_string(WTERMSIG(status)) + ")");
    if (WEXITSTATUS(status) != 0)
        throw InputError("povray: failed (exit " + std::to_string(WEXITSTATUS(status)) +
                         "): " + FirstErrorLine(logText));
    const auto png = dir.path / "out.png";
    if (!std::filesystem::exists(png))
        throw InputError("povray: finished without writing an image: " + FirstErrorLine(logText));
    RgbImage img = ReadRgbImage(png.string());
    if (img.width != width || img.height != height)
        throw InputError("povray: wrote a " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                         " image, expected " + std::to_string(width) + "x" + std::to_string(height));
    return img;
}

RgbImage RenderWithPovRay(const Scene& scene, const PovRunOptions& options, std::string* povText) {
    if (!NeedsPerChannelRenders(scene)) {
        const std::string pov = ExportPov(scene, -1);
        if (povText) *povText = pov;
        return RunPovRay(pov, scene.width, scene.height, options);
    }
    RgbImage merged;
    for (int c = 0; c < 3; ++c) {
        const std::string pov = ExportPov(scene, c);
        if (povText && c == 0) *povText = pov;
        RgbImage one = RunPovRay(pov, scene.width, scene.height, options);
        if (c == 0) merged = one;
        for (std::size_t i = std::size_t(c); i < merged.rgb.size(); i += 3) merged.rgb[i] = one.rgb[i];
    }
    return merged;
}

}  // namespace slr
