# SPDX-License-Identifier: MIT
lesdem_add_example(lesdem-bedload main.cpp)
