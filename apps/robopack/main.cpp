#include "commands.hpp"

#include <iostream>

int main(int argc, char** argv) {
  robopack::cli::Io io{std::cout, std::cerr};
  return robopack::cli::run(argc, argv, io);
}
