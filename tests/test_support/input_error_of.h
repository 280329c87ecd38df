#pragma once
// The message of the InputError a reader throws, for tests that check what it names.
#include <string>

#include <gtest/gtest.h>

#include "core/common/input_error.h"

namespace gesturegen::test {

// What `read()` throws as an InputError; a test failure (and "") when it throws nothing. Any
// other exception escapes and fails the test too, as it would escape the reader's caller.
template <typename F>
std::string input_error_of(F&& read) {
  try {
    read();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

}  // namespace gesturegen::test
