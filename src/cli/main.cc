// granforce: force statistics and pressure cells of dense granular packings.
#include <cstdio>
#include <exception>
#include <vector>

#include "src/cli/commands.h"
#include "src/errors.h"

namespace {

using Adder = void (*)(CLI::App&);
// The command table: add a line here when adding cmd_<name>.cc.
const std::vector<Adder> kCommands = {
    granforce::cli::add_analyze_command,
    granforce::cli::add_design_cell_command,
    granforce::cli::add_dem_command,
    granforce::cli::add_import_command,
    granforce::cli::add_export_command,
    granforce::cli::add_pdf_command,
    granforce::cli::add_generate_command,
    granforce::cli::add_fit_command,
    granforce::cli::add_fit_table_command,
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granforce " GRANFORCE_VERSION
               ": force statistics and pressure-cell analysis of dense granular packings"};
  app.require_subcommand(1);
  app.set_version_flag("--version", GRANFORCE_VERSION);
  for (Adder add : kCommands) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const granforce::InputError& e) {
    std::fprintf(stderr, "granforce: error: %s\n", e.what());
    return 2;
  } catch (const granforce::NumericalError& e) {
    std::fprintf(stderr, "granforce: numerical failure: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granforce: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
