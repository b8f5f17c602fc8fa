// idv: importance-driven diagnostic workstation, command-line tool.
#include <exception>
#include <iostream>

#include "Commands.h"
#include "idv/core/Errors.h"
#include "idv/core/MemoryPolicy.h"

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  CLI::App app{"idv: importance-driven volume visualization for lung CT and breast DCE-MRI"};
  app.set_version_flag("--version", std::string("idv ") + IDV_VERSION);
  app.require_subcommand(1);
  idv::cli::addPhantomCommand(app);
  idv::cli::addDemoCommand(app);
  idv::cli::addInfoCommand(app);
  idv::cli::addConvertCommand(app);
  idv::cli::addRenderCommand(app);
  idv::cli::addDetectCommand(app);
  idv::cli::addBenchCommand(app);
  idv::cli::addReportCommand(app);
  idv::cli::addSliceCommand(app);
  idv::cli::addDceCommand(app);
  idv::cli::addPacsCommand(app);
  idv::cli::addBatchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "idv: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "idv: error: unexpected failure\n";
    return 1;
  }
  return 0;
}
