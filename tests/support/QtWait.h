// For widget and job tests: process Qt events until a condition holds or a timeout passes.
#pragma once

#include <QCoreApplication>
#include <QElapsedTimer>

namespace idv::test {

/// True when `done()` became true within `ms` milliseconds of processing events.
template <typename Pred>
bool waitFor(Pred done, int ms = 60000) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  return done();
}

}  // namespace idv::test
