#include "commands.hpp"
namespace hymesh::app {
void register_quality(CLI::App&) {}
}
