#include "commands.hpp"
namespace hymesh::app {
void register_convert(CLI::App&) {}
}
