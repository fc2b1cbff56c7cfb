// The other translation units of this program each include one public header alone; that they
// compile is the test. Running it checks that they also link.
int main() { return 0; }
