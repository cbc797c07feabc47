// Writes gravitasd's embedded default configuration to the file named by its argument: the
// build's source of the Debian package's /etc/gravitas/gravitasd.toml, so that the conffile is
// the embedded text, comments and all.
#include <fstream>
#include <iostream>

#include "daemon/service/config.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: gravitas_print_embedded_config OUTPUT_FILE\n";
    return 2;
  }
  std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
  out << gravitas::daemon::service::embedded_config();
  out.close();
  if (!out) {
    std::cerr << "gravitas_print_embedded_config: cannot write " << argv[1] << '\n';
    return 1;
  }
  return 0;
}
