// libFuzzer target: the scalar expression language of problem files, through its three uses
// (evaluation, vector functions of x1..x3, translation to C++). Any input must give a value or
// throw std::invalid_argument with one line; nesting is bounded, so no input overflows the stack.
#include "filtersynth/io/scalar_expression.hpp"

#include "fuzz_support.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

using filtersynth::fuzz::check_message;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace filtersynth::synthesis;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::map<std::string, double> symbols = {{"g", 9.8}, {"k", 2.0}};
  try {
    (void)evaluate_expression(text, symbols);
  } catch (const std::invalid_argument& e) {
    check_message(e);
  }
  try {
    const VectorFunction f = compile_vector_function({text}, 3, symbols);
    (void)f(Vector::Constant(3, 0.25));
    const CppExpression c = expression_to_cpp(text, 3, symbols);
    if (c.code.empty() || c.code.find('\n') != std::string::npos) std::abort();
  } catch (const std::invalid_argument& e) {
    check_message(e);
  }
  return 0;
}
