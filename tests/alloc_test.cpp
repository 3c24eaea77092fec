// The hot path allocates nothing: a right-hand side, an RK4 step and a walker step between
// events are counted with a replaced global operator new.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/engine/simulate.h"
#include "core/physics/rk4.h"

namespace {
std::atomic<long> g_allocs{0};
std::atomic<bool> g_counting{false};

// every form of new and delete is replaced, so that each pair goes through malloc and free
// (AddressSanitizer checks that they match) and every allocation is counted
void* counted_malloc(std::size_t n, std::size_t align = 0) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  return align ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
}
void* throwing_malloc(std::size_t n, std::size_t align = 0) {
  if (void* p = counted_malloc(n, align)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return throwing_malloc(n); }
void* operator new[](std::size_t n) { return throwing_malloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return throwing_malloc(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return throwing_malloc(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

using namespace reinit;

TEST_CASE("a right-hand side, an RK4 step and a walker step allocate nothing", "[alloc]") {
  Scenario sc;
  const Model m = make_model(sc.model);
  const Snapshot snap = make_snapshot(m, sc);
  Walker w(m, sc.dt);
  w.start_from(snap);
  State dx;
  Terms t;
  Rk4<State> rk;
  State x = snap.x;
  auto sys = [&](const State& y, State& dy) { rhs(m, snap.disc, y, dy); };
  g_allocs = 0;
  g_counting = true;
  for (int i = 0; i < 100; ++i) rhs(m, snap.disc, snap.x, dx, &t);
  for (int i = 0; i < 100; ++i) rk.step(sys, x, sc.dt);
  // walker steps through touchdowns and releases (BSP records go to a reserved vector)
  for (int i = 0; i < 4000; ++i) w.advance();
  g_counting = false;
  CHECK(w.bsps().size() >= 2);
  CHECK(g_allocs.load() == 0);
}
