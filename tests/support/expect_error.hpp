// expect_error_mentioning / EXPECT_ERROR_MENTIONING: the "this call must throw Error, and the
// message must name the culprit" check that the parameter, config and input tests all share.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <initializer_list>
#include <string>
#include <utility>

namespace ratslam::test {

//! Runs f and records a gtest failure unless it throws Error (or a type derived from it) whose
//! what() contains every one of needles. Nothing thrown, or another exception type, is a failure.
template <typename Error, typename F>
void expect_error_mentioning(F&& f, std::initializer_list<std::string> needles) {
  std::string wanted;
  for (const std::string& needle : needles) wanted += (wanted.empty() ? "'" : ", '") + needle + "'";
  try {
    std::forward<F>(f)();
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const std::string& needle : needles) {
      if (msg.find(needle) == std::string::npos) {
        ADD_FAILURE() << "'" << needle << "' missing from: " << msg;
      }
    }
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an error mentioning " << wanted
                  << ", got another exception type: " << e.what();
    return;
  } catch (...) {
    ADD_FAILURE() << "expected an error mentioning " << wanted << ", got a non-std exception";
    return;
  }
  ADD_FAILURE() << "expected an error mentioning " << wanted << ", nothing was thrown";
}

template <typename Error, typename F>
void expect_error_mentioning(F&& f, const std::string& needle) {
  expect_error_mentioning<Error>(std::forward<F>(f), {needle});
}

}  // namespace ratslam::test

//! EXPECT_ERROR_MENTIONING(Error, statement, needle or {needles...}): expect_error_mentioning on
//! `statement`, with the caller's file and line attached to any failure.
#define EXPECT_ERROR_MENTIONING(Error, statement, ...)                                \
  do {                                                                                \
    SCOPED_TRACE("EXPECT_ERROR_MENTIONING(" #Error ", " #statement ")");              \
    ::ratslam::test::expect_error_mentioning<Error>([&] { statement; }, __VA_ARGS__); \
  } while (false)
