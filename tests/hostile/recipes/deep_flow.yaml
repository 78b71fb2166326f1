# expect: 3:381: nested more than 64 levels deep
name: deep flow nesting
steps: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{sequence: [{wait: 1s}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]}]
