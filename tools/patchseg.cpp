// patchseg: segment 3D human meshes into body parts.
//
// Exit codes: 0 success; 2 a bad command line (an unknown option, a value out
// of range, an unknown PATCHSEG_* value); 3 bad input: a file that cannot be
// read, is malformed, or holds a mesh the method cannot process (too
// degenerate, too large for the memory), the message naming the file; 4 an
// OpenCL device problem, naming the device; 1 only for a bug. `segment
// --out-dir` segments the other meshes past one that fails, then exits 3.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "host/core/error.hpp"
#include "tools/commands/commands.hpp"
#include "tools/kernel_choice_options.hpp"
#include "tools/runtime_settings.hpp"

int main(int argc, char** argv) {
  CLI::App app{"PatchSeg: deep patch-based segmentation of 3D human meshes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "patchseg 0.1.0");
  try {
    // The environment, read once (tools/runtime_settings.hpp lists the variables).
    patchseg::tools::RuntimeSettings settings = patchseg::tools::read_runtime_settings();
    patchseg::tools::apply_runtime_settings(settings);
    // Given before or after the verb; set before the verb's command runs.
    app.fallthrough();
    app.add_flag_callback(
        "--verbose", [&settings] { patchseg::tools::apply_runtime_settings(settings, true); },
        "Also print the OpenCL compiler's diagnostics of the kernels (always kept in " +
            (settings.build_log.empty() ? std::string("no file: neither XDG_CACHE_HOME nor HOME is set")
                                        : settings.build_log) +
            ")");
    // --gemm, --conv, --device-path: the kernel choices, over their variables.
    patchseg::tools::add_kernel_choice_options(app, settings);
    patchseg::tools::add_info_command(app);
    patchseg::tools::add_mannequin_command(app);
    patchseg::tools::add_geodesic_command(app);
    patchseg::tools::add_patch_command(app);
    patchseg::tools::add_dataset_command(app);
    patchseg::tools::add_evaluate_command(app, settings);
    patchseg::tools::add_devices_command(app, settings);
    patchseg::tools::add_tune_command(app, settings);
    patchseg::tools::add_features_command(app);
    patchseg::tools::add_preprocess_command(app, settings);
    patchseg::tools::add_train_command(app, settings);
    patchseg::tools::add_segment_command(app, settings);
    patchseg::tools::add_subdivide_command(app);
    patchseg::tools::add_perturb_command(app);
    patchseg::tools::add_report_command(app);
    patchseg::tools::add_refine_command(app, settings);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const patchseg::UsageError& e) {
    std::cerr << "patchseg: error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  } catch (const patchseg::InputError& e) {
    std::cerr << "patchseg: error: " << e.what() << "\n";
    return 3;
  } catch (const patchseg::DegenerateMeshError& e) {
    std::cerr << "patchseg: error: " << e.what() << "\n";
    return 3;
  } catch (const patchseg::DeviceError& e) {
    std::cerr << "patchseg: OpenCL error: " << e.what() << "\n";
    return 4;
  } catch (const std::bad_alloc&) {
    std::cerr << "patchseg: error: not enough memory for this input\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "patchseg: internal error (a bug): " << e.what() << "\n";
    return 1;
  }
  return 0;
}
