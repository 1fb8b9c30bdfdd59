// The main of every test binary: the language knows the component kinds only once the catalog
// has installed their schemas, as the `srl` executable does first thing.
#include <gtest/gtest.h>

#include "runtime/kinds/catalog.h"

int main(int argc, char** argv) {
  srl::runtime::InstallComponentKinds();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
