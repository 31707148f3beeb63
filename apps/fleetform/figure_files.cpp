#include "figure_files.hpp"

#include <filesystem>

#include "fleetform/io/files.hpp"
#include "fleetform/plot/plot.hpp"

namespace fleetform::cli {

bool is_write_failure(const std::exception& e) {
  return dynamic_cast<const io::WriteError*>(&e) ||
         dynamic_cast<const std::filesystem::filesystem_error*>(&e) ||
         dynamic_cast<const plot::IncompleteFile*>(&e);
}

}  // namespace fleetform::cli
