% Writes the Octave-made .mat files of tests/io/mat_import_test.cpp (issue 13, section 4):
%   octave --no-gui --quiet make_octave_mat.m
% (Octave 7.3 cannot write -v7.3: "not yet implemented"; the v7.3 file of the test is written
% by libmatio itself.)
% The HDD servo model at 26.4 kHz: num/den as rows (double), the same den as a single column,
% complex zeros/poles and a gain, the sample time Ts, and a 2x2 matrix the importer must refuse.
num = [1.448 3.685 0.1836];
den = [1 -1.978 0.9788 0];
den_single_col = single(den');
z = [-0.5+0.2i; -0.5-0.2i];
p = [0.9 0.8+0.1i 0.8-0.1i];
k = 2.5;
Ts = 1/26400;
M = [1 2; 3 4];
label = 'hdd';
save('-v7', 'octave_v7.mat', 'num', 'den', 'den_single_col', 'z', 'p', 'k', 'Ts', 'M', 'label');

