#include <iostream>
int main() { std::cout << "liotrack\n"; return 0; }
