#include "robopack/rules/engine.hpp"
// Implementation lands with the rule-engine work.
