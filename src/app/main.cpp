#include "app/app.h"

int main(int argc, char** argv) {
  return whitted::run_app(argc, argv);
}
