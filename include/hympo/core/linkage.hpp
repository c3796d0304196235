/// @file linkage.hpp
/// Where hympo's non-template functions are compiled. Header-only (the default), the headers
/// define them `inline`, as any header-only library does. A program that links the compiled
/// part of hympo (CMake `hympo::kernels`, or `src/hympo_kernels.cpp` compiled by hand) is built
/// with `HYMPO_COMPILED_KERNELS`: its translation units then see only the declarations of the
/// cold, non-template functions (configuration checks, file and checkpoint I/O, the CSV curve,
/// the thread pool's set-up), and `src/hympo_kernels.cpp`, which defines
/// `HYMPO_KERNELS_SOURCE`, compiles their one definition.
///
/// A program uses one mode in all of its files (the CMake target sees to that).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#if defined(HYMPO_COMPILED_KERNELS) && !defined(HYMPO_KERNELS_SOURCE)
#define HYMPO_HEADER_DEFINITIONS 0  ///< the definitions below come from the kernels library
#else
#define HYMPO_HEADER_DEFINITIONS 1  ///< the headers define the functions (header-only, or the library's source)
#endif

#if defined(HYMPO_KERNELS_SOURCE)
#define HYMPO_DEF  ///< the library's one definition
#elif HYMPO_HEADER_DEFINITIONS
#define HYMPO_DEF inline  ///< header-only
#else
#define HYMPO_DEF  ///< a declaration of the library's definition
#endif

/// The float instantiations the compiled part holds are written once, in their headers, as
/// `HYMPO_INSTANTIATION template ...;` inside `#if HYMPO_INSTANTIATIONS`: an explicit
/// instantiation declaration (`extern template`) in a program built with HYMPO_COMPILED_KERNELS,
/// the definition in the library's source, and nothing header-only.
#if defined(HYMPO_KERNELS_SOURCE)
#define HYMPO_INSTANTIATIONS 1
#define HYMPO_INSTANTIATION
#elif defined(HYMPO_COMPILED_KERNELS)
#define HYMPO_INSTANTIATIONS 1
#define HYMPO_INSTANTIATION extern
#else
#define HYMPO_INSTANTIATIONS 0
#define HYMPO_INSTANTIATION extern
#endif
